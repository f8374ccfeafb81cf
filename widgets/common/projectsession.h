// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QObject>
#include <QString>

#include <filesystem>
#include <memory>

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

    /// Announces that `what` ("videos", "tracks", "labels", "models", "jobs", ...) changed.
    void notifyChanged(const QString& what);

Q_SIGNALS:
    void projectOpened();
    /// Sent while project() is still valid, so views can save what they hold.
    void projectAboutToClose();
    /// Sent after the project is closed (project() is nullptr).
    void projectClosed();
    void dataChanged(const QString& what);

private:
    std::unique_ptr<db::Project> m_project;
    JobRunner* m_jobs;
    LogModel* m_log;
};

/// db::Project::open(file) run on a worker thread while the calling thread's event loop keeps
/// running (paints and timers go on; user input waits until it is done, so nothing re-enters
/// the caller), for the GUI thread: the integrity check of a large project reads every page
/// (about 1 s for 500 MB); the worker runs at kLoaderNice. The project's connection is then
/// used by the calling thread only.
/// Throws what Project::open throws (core::FileError with one line naming the file).
std::unique_ptr<db::Project> openProjectOffThread(const std::filesystem::path& file);

} // namespace hp::ui
