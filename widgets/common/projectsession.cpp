// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/common/projectsession.h"

#include "db/project.h"

namespace hp::ui {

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
