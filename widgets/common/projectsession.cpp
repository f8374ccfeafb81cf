// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/common/projectsession.h"

#include "db/project.h"
#include "widgets/video/loaderpool.h"

#include <QEventLoop>
#include <QThread>

#include <exception>

namespace hp::ui {

std::unique_ptr<db::Project> openProjectOffThread(const std::filesystem::path& file)
{
    std::unique_ptr<db::Project> project;
    std::exception_ptr error;
    std::unique_ptr<QThread> worker(QThread::create([&] {
        core::setThreadNice(kLoaderNice); // the GUI thread keeps painting first
        try {
            project = std::make_unique<db::Project>(db::Project::open(file));
        } catch (...) {
            error = std::current_exception();
        }
    }));
    QEventLoop loop;
    // Queued to this thread, so a worker that ends before exec() still ends the loop.
    QObject::connect(worker.get(), &QThread::finished, &loop, &QEventLoop::quit);
    worker->start();
    loop.exec(QEventLoop::ExcludeUserInputEvents);
    worker->wait();
    if (error)
        std::rethrow_exception(error);
    return project;
}

ProjectSession::ProjectSession(JobRunner* jobs, LogModel* log, QObject* parent)
    : QObject(parent)
    , m_jobs(jobs)
    , m_log(log)
{
}

ProjectSession::~ProjectSession() = default;

void ProjectSession::setProject(std::unique_ptr<db::Project> project)
{
    if (m_project)
        closeProject();
    m_project = std::move(project);
    if (m_project)
        Q_EMIT projectOpened();
}

void ProjectSession::closeProject()
{
    if (!m_project)
        return;
    Q_EMIT projectAboutToClose();
    m_project.reset();
    Q_EMIT projectClosed();
}

void ProjectSession::notifyChanged(const QString& what)
{
    Q_EMIT dataChanged(what);
}

} // namespace hp::ui
