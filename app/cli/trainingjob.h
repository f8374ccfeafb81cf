// SPDX-License-Identifier: GPL-3.0-or-later
// A training run recorded in the project, shared by `train states`, `train acp` and
// `train grasp`: the job row (created running, finished with the outcome), progress and
// messages mirrored into it, the trainer's series into job_metrics and its checkpoints into
// the models table, so the GUI can plot a run and re-use its model.
#pragma once

#include "core/base/feedback.h"
#include "db/jobrepository.h"
#include "ml/base/trainingobserver.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

namespace hp::db {
class Project;
}

namespace hp::app {

/// The config a job row stores: the trainer's config JSON plus the command's settings the
/// trainer does not hold (the output file, input folders, the data split), so the GUI's Clone
/// and Resume can fill every launcher field from the row.
std::string jobConfig(std::string_view trainerConfig, const nlohmann::json& commandSettings);

/// A job row for one training run: created running, finished with the outcome.
class JobScope {
public:
    JobScope(db::Project& project, std::string_view kind, std::string_view title,
             std::string_view config);
    JobScope(const JobScope&) = delete;
    JobScope& operator=(const JobScope&) = delete;
    /// A scope left without succeed() or fail() finishes the job as failed while an exception
    /// unwinds it, as succeeded otherwise.
    ~JobScope();

    /// Records how the run ended: canceled for core::CanceledError, failed otherwise.
    void fail(const std::exception& e);
    void succeed();
    std::int64_t id() const noexcept { return m_id; }
    db::JobRepository& jobs() noexcept { return m_jobs; }

private:
    db::JobRepository m_jobs;
    std::int64_t m_id = 0;
    bool m_open = true;
};

/// Forwards progress, messages and cancellation to `parent` (the console) and mirrors them
/// into the job row (progress with rate and ETA at most once a second, messages as job_log
/// lines).
class JobFeedback final : public core::Feedback {
public:
    JobFeedback(core::Feedback& parent, JobScope& job);

protected:
    void onProgress(const core::Progress& p) override;
    void onMessage(core::LogLevel level, std::string_view text) override;
    bool externalCancel() const override { return m_parent.isCanceled(); }

private:
    core::Feedback& m_parent;
    JobScope& m_job;
    core::RateMeter m_meter;
    std::chrono::steady_clock::time_point m_last{};
};

/// Which checkpoints of a run become `models` rows.
enum class ModelRows {
    FinalOnly,      ///< the --out file (states: the interval files rotate)
    EveryCheckpoint ///< snapshots as well (ACP, GUN-71: each one is a model to evaluate)
};

/// The trainer's series into job_metrics; each checkpoint into job_log and, as `rows` says,
/// into the models table (kind, method and the run's config JSON as given).
class JobRecorder final : public ml::TrainingObserver {
public:
    JobRecorder(db::Project& project, JobScope& job, std::string kind, std::string method,
                std::string config, ModelRows rows);

    void onMetric(std::string_view series, std::int64_t step, double epoch, double value) override;
    void onCheckpoint(const std::filesystem::path& file, int epoch, bool final) override;

private:
    db::Project& m_project;
    JobScope& m_job;
    std::string m_kind, m_method, m_config;
    ModelRows m_rows;
};

/// Runs `work` with the job row kept up to date: succeeded, failed (error) or canceled.
template <typename F>
auto recordJob(JobScope& job, F&& work)
{
    try {
        auto result = work();
        job.succeed();
        return result;
    } catch (const std::exception& e) {
        job.fail(e);
        throw;
    }
}

} // namespace hp::app
