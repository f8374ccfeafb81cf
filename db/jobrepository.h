// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::db {

class Connection;

enum class JobStatus { Queued, Running, Succeeded, Failed, Canceled };

std::string_view jobStatusName(JobStatus status) noexcept;
/// Parses a stored status; throws core::InvalidArgument for unknown text.
JobStatus parseJobStatus(std::string_view text);

struct JobRecord {
    std::int64_t id = 0;
    std::string kind;
    std::string title;
    std::string config; ///< JSON
    JobStatus status = JobStatus::Queued;
    std::string stage;
    double progress = 0;
    std::optional<double> rate;
    std::string unit;
    std::optional<double> etaSeconds;
    std::string error;
    std::optional<std::int64_t> pid;
    std::string heartbeatAt;
    std::optional<std::int64_t> parentJobId;
    std::string createdAt;
    std::string startedAt;
    std::string finishedAt;
};

struct MetricPoint {
    std::int64_t step = 0;
    std::optional<double> epoch;
    double value = 0;
};

/// Jobs, their logs and metric series. Every call is one short transaction of its own, so a
/// headless job and the GUI can share the project file.
class JobRepository {
public:
    explicit JobRepository(Connection& connection)
        : m_connection(connection)
    {
    }

    std::int64_t create(std::string_view kind, std::string_view title, std::string_view config,
                        std::optional<std::int64_t> parentJobId = std::nullopt);
    void markRunning(std::int64_t id, std::int64_t pid);
    void updateProgress(std::int64_t id, std::string_view stage, double progress,
                        std::optional<double> rate, std::string_view unit,
                        std::optional<double> etaSeconds);
    void finish(std::int64_t id, JobStatus status, std::string_view error = {});
    void appendLog(std::int64_t id, std::string_view level, std::string_view message);
    void addMetric(std::int64_t id, std::string_view series, std::int64_t step,
                   std::optional<double> epoch, double value);

    std::optional<JobRecord> find(std::int64_t id);
    /// Newest first.
    std::vector<JobRecord> list();
    std::vector<MetricPoint> metrics(std::int64_t id, std::string_view series);
    std::vector<std::string> metricSeries(std::int64_t id);
    std::vector<std::pair<std::string, std::string>> log(std::int64_t id, std::int64_t afterId = 0);

private:
    Connection& m_connection;
};

} // namespace hp::db
