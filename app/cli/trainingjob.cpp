// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/trainingjob.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "db/connection.h"
#include "db/project.h"

#include <optional>
#include <unistd.h>

namespace fs = std::filesystem;

namespace hp::app {

std::string jobConfig(std::string_view trainerConfig, const nlohmann::json& commandSettings)
{
    nlohmann::json config = nlohmann::json::parse(trainerConfig);
    config.update(commandSettings);
    return config.dump();
}

JobScope::JobScope(db::Project& project, std::string_view kind, std::string_view title,
                   std::string_view config)
    : m_jobs(project.connection())
{
    m_id = m_jobs.create(kind, title, config);
    m_jobs.markRunning(m_id, ::getpid());
}

JobScope::~JobScope()
{
    if (!m_open)
        return;
    try {
        m_jobs.finish(m_id, std::uncaught_exceptions() ? db::JobStatus::Failed
                                                       : db::JobStatus::Succeeded);
    } catch (...) {
        // A destructor must not throw; the row stays "running", which the GUI shows as stale.
    }
}

void JobScope::fail(const std::exception& e)
{
    m_open = false;
    const bool canceled = dynamic_cast<const core::CanceledError*>(&e) != nullptr;
    m_jobs.finish(m_id, canceled ? db::JobStatus::Canceled : db::JobStatus::Failed, e.what());
}

void JobScope::succeed()
{
    m_open = false;
    m_jobs.finish(m_id, db::JobStatus::Succeeded);
}

JobFeedback::JobFeedback(core::Feedback& parent, JobScope& job)
    : m_parent(parent)
    , m_job(job)
{
}

void JobFeedback::onProgress(const core::Progress& p)
{
    if (p.stage != m_parent.lastProgress().stage)
        m_parent.setStage(p.stage);
    m_parent.setProgress(p.done, p.total, p.unit);
    m_meter.update(p.done, p.total);
    const auto now = std::chrono::steady_clock::now();
    if (now - m_last < std::chrono::seconds(1) && p.done < p.total)
        return;
    m_last = now;
    const double eta = m_meter.etaSeconds();
    m_job.jobs().updateProgress(m_job.id(), p.stage, p.fraction(),
                                m_meter.rate() > 0 ? std::optional(m_meter.rate()) : std::nullopt,
                                p.unit, eta >= 0 ? std::optional(eta) : std::nullopt);
}

void JobFeedback::onMessage(core::LogLevel level, std::string_view text)
{
    m_parent.message(level, text);
    m_job.jobs().appendLog(m_job.id(), core::logLevelName(level), text);
}

JobRecorder::JobRecorder(db::Project& project, JobScope& job, std::string kind, std::string method,
                         std::string config, ModelRows rows)
    : m_project(project)
    , m_job(job)
    , m_kind(std::move(kind))
    , m_method(std::move(method))
    , m_config(std::move(config))
    , m_rows(rows)
{
}

void JobRecorder::onMetric(std::string_view series, std::int64_t step, double epoch, double value)
{
    m_job.jobs().addMetric(m_job.id(), series, step, epoch, value);
}

void JobRecorder::onCheckpoint(const fs::path& file, int epoch, bool final)
{
    m_job.jobs().appendLog(m_job.id(), "info",
                           core::str("checkpoint ", file.string(), " (", epoch, " epochs)"));
    if (!final && m_rows == ModelRows::FinalOnly)
        return;
    db::writeTransaction(m_project.connection(), [&] {
        m_project.connection()
            .prepare("INSERT INTO models (kind, method, name, path, job_id, epoch, config) "
                     "VALUES (?, ?, ?, ?, ?, ?, ?)")
            .bindAll(m_kind, m_method, file.stem().string(),
                     m_project.storePath(fs::absolute(file)), m_job.id(), std::int64_t(epoch),
                     m_config)
            .run();
    });
}

} // namespace hp::app
