// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/serialloader.h"

#include "core/base/threadpriority.h"
#include "widgets/video/loaderpool.h"

#include <QThreadPool>

#include <exception>

namespace hp::ui {

SerialLoader::SerialLoader()
    : m_pool(std::make_unique<QThreadPool>())
{
    m_pool->setMaxThreadCount(1);
}

SerialLoader::~SerialLoader()
{
    m_pool->waitForDone();
}

void SerialLoader::start(std::function<void()> task)
{
    m_pool->start([task = std::move(task)] {
        core::setThreadNice(kLoaderNice);
        try {
            task();
        } catch (const std::exception&) {
            // The task's own business: an escaping exception would end the program.
        }
    });
}

void SerialLoader::waitForDone()
{
    m_pool->waitForDone();
}

} // namespace hp::ui
