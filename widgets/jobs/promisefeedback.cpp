// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/jobs/promisefeedback.h"

namespace hp::ui {

void PromiseFeedback::onProgress(const core::Progress& progress)
{
    m_meter.update(progress.done, progress.total);
    if (m_report)
        m_report(progress.fraction(), QString::fromStdString(progress.stage),
                 QString::fromStdString(m_meter.describe(progress.unit)));
}

} // namespace hp::ui
