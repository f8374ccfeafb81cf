// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/common/projectsession.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "db/project.h"
#include "widgets/video/loaderpool.h"

#include <QEventLoop>
#include <QThread>

#include <exception>

namespace hp::ui {
namespace {

/// The background integrity check's nice value: the lowest. Nobody waits for it, and at
/// kLoaderNice it was one more runnable thread beside the GUI thread while the user works
/// (bench_gui "use" stalls 208-255 ms, mostly run-queue time, at load 6-7).
constexpr int kCheckNice = 19;

} // namespace

std::unique_ptr<db::Project> openProjectOffThread(const std::filesystem::path& file, bool readOnly)
{
    std::unique_ptr<db::Project> project;
    std::exception_ptr error;
    std::unique_ptr<QThread> worker(QThread::create([&] {
        core::setThreadNice(kLoaderNice); // the GUI thread keeps painting first
        try {
            project = std::make_unique<db::Project>(
                db::Project::open(file, readOnly, db::OpenCheck::Quick));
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

ProjectSession::~ProjectSession()
{
    stopIntegrityCheck();
}

void ProjectSession::setProject(std::unique_ptr<db::Project> project)
{
    if (m_project)
        closeProject();
    stopIntegrityCheck();
    m_project = std::move(project);
    if (m_project)
        Q_EMIT projectOpened();
}

void ProjectSession::closeProject()
{
    if (!m_project)
        return;
    Q_EMIT projectAboutToClose();
    stopIntegrityCheck();
    m_project.reset();
    Q_EMIT projectClosed();
}

void ProjectSession::startIntegrityCheck()
{
    stopIntegrityCheck();
    if (!m_project)
        return;
    auto feedback = std::make_shared<core::Feedback>();
    auto problem = std::make_shared<QString>();
    m_checkFeedback = feedback;
    m_checker.reset(QThread::create([file = m_project->file(), feedback, problem] {
        core::setThreadNice(kCheckNice);
        try {
            db::Project::verify(file, *feedback);
        } catch (const core::CanceledError&) {
        } catch (const std::exception& e) {
            *problem = QString::fromUtf8(e.what());
        }
    }));
    // Queued to this thread; a check stopped by stopIntegrityCheck() no longer owns
    // m_checkFeedback (the shared pointer, unlike a thread's address, is never reused).
    QThread* checker = m_checker.get();
    connect(checker, &QThread::finished, this, [this, feedback, problem] {
        if (m_checkFeedback != feedback)
            return;
        m_checker->wait();
        m_checker.reset();
        m_checkFeedback.reset();
        if (!feedback->isCanceled())
            Q_EMIT integrityChecked(*problem);
    });
    checker->start();
}

void ProjectSession::stopIntegrityCheck()
{
    if (!m_checker)
        return;
    m_checkFeedback->cancel();
    m_checker->wait();
    m_checker.reset();
    m_checkFeedback.reset();
}

void ProjectSession::notifyChanged(const QString& what)
{
    Q_EMIT dataChanged(what);
}

} // namespace hp::ui
