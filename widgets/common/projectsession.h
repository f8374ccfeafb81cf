// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QObject>
#include <QString>

#include <filesystem>
#include <memory>

class QThread;

namespace hp::core {
class Feedback;
}
namespace hp::db {
class Project;
}

namespace hp::ui {

class JobRunner;
class LogModel;

/// The open project and the services every view shares (job runner, log). It is the one
/// notifier views subscribe to: when a project opens or closes, or when a job changes what is
/// stored, it says so and each view reloads what it shows. GUI-thread object; background jobs
/// open their own connections (Project::connect) and never touch project() directly.
class ProjectSession : public QObject {
    Q_OBJECT
public:
    ProjectSession(JobRunner* jobs, LogModel* log, QObject* parent = nullptr);
    ~ProjectSession() override;

    /// The open project, or nullptr.
    db::Project* project() const noexcept { return m_project.get(); }
    void setProject(std::unique_ptr<db::Project> project);
    void closeProject();

    JobRunner* jobs() const noexcept { return m_jobs; }
    LogModel* log() const noexcept { return m_log; }

    /// Starts db::Project::verify() of the open project's file (the full integrity check, which
    /// reads every page: 1.3 s warm, 8-10 s cold for 500 MB) on a thread of its own at
    /// nice 19 with its own read-only connection; the views keep working meanwhile.
    /// integrityChecked() tells the result. A new project, closeProject() or the session's
    /// end cancels it (within milliseconds). No-op without a project.
    void startIntegrityCheck();
    /// Whether startIntegrityCheck()'s check is still running.
    bool isCheckingIntegrity() const noexcept { return m_checker != nullptr; }

    /// Announces that `what` ("videos", "tracks", "labels", "models", "jobs", ...) changed.
    void notifyChanged(const QString& what);

Q_SIGNALS:
    void projectOpened();
    /// Sent while project() is still valid, so views can save what they hold.
    void projectAboutToClose();
    /// Sent after the project is closed (project() is nullptr).
    void projectClosed();
    void dataChanged(const QString& what);
    /// The background check of the open project ended: `problem` is empty when the file is
    /// sound, else the one-line error ("<file>: project file is damaged (...)", or "cannot be
    /// opened" for an I/O error). Not sent when it was canceled.
    void integrityChecked(const QString& problem);

private:
    void stopIntegrityCheck();

    std::unique_ptr<db::Project> m_project;
    std::unique_ptr<QThread> m_checker;
    std::shared_ptr<core::Feedback> m_checkFeedback;
    JobRunner* m_jobs;
    LogModel* m_log;
};

/// db::Project::open(file, false, OpenCheck::Quick) run on a worker thread while the calling
/// thread's event loop keeps running (paints and timers go on; user input waits until it is
/// done, so nothing re-enters the caller), for the GUI thread: the quick open reads a few pages
/// (milliseconds, but a cold disk or a migration can take longer); the worker runs at
/// kLoaderNice. The full check is ProjectSession::startIntegrityCheck(), after setProject().
/// With `readOnly` the project is opened read-only (after a check found damage). The project's
/// connection is then used by the calling thread only.
/// Throws what Project::open throws (core::FileError with one line naming the file).
std::unique_ptr<db::Project> openProjectOffThread(const std::filesystem::path& file,
                                                  bool readOnly = false);

} // namespace hp::ui
