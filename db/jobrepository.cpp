// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/jobrepository.h"

#include "core/base/error.h"
#include "db/connection.h"

#include <array>

namespace hp::db {
namespace {

constexpr std::array<std::string_view, 5> kStatusNames = {"queued", "running", "succeeded",
                                                          "failed", "canceled"};

constexpr const char* kSelectJobs =
    "SELECT id, kind, title, config, status, stage, progress, rate, unit, eta_seconds, "
    "coalesce(error, ''), pid, coalesce(heartbeat_at, ''), parent_job_id, created_at, "
    "coalesce(started_at, ''), coalesce(finished_at, '') FROM jobs ";

JobRecord readJob(const Statement& st)
{
    JobRecord j;
    j.id = st.columnInt(0);
    j.kind = st.columnText(1);
    j.title = st.columnText(2);
    j.config = st.columnText(3);
    j.status = parseJobStatus(st.columnText(4));
    j.stage = st.columnText(5);
    j.progress = st.columnDouble(6);
    j.rate = st.columnOptionalDouble(7);
    j.unit = st.columnText(8);
    j.etaSeconds = st.columnOptionalDouble(9);
    j.error = st.columnText(10);
    j.pid = st.columnOptionalInt(11);
    j.heartbeatAt = st.columnText(12);
    j.parentJobId = st.columnOptionalInt(13);
    j.createdAt = st.columnText(14);
    j.startedAt = st.columnText(15);
    j.finishedAt = st.columnText(16);
    return j;
}

} // namespace

std::string_view jobStatusName(JobStatus status) noexcept
{
    return kStatusNames[std::size_t(status)];
}

JobStatus parseJobStatus(std::string_view text)
{
    for (std::size_t i = 0; i < kStatusNames.size(); ++i) {
        if (kStatusNames[i] == text)
            return JobStatus(i);
    }
    throw core::InvalidArgument("job status", "unknown value '" + std::string(text) + "'");
}

std::int64_t JobRepository::create(std::string_view kind, std::string_view title,
                                   std::string_view config, std::optional<std::int64_t> parent)
{
    std::int64_t id = 0;
    writeTransaction(m_connection, [&] {
        m_connection
            .prepare("INSERT INTO jobs(kind, title, config, parent_job_id) VALUES (?, ?, ?, ?)")
            .bindAll(kind, title, config, parent)
            .run();
        id = m_connection.lastInsertId();
    });
    return id;
}

void JobRepository::markRunning(std::int64_t id, std::int64_t pid)
{
    writeTransaction(m_connection, [&] {
        m_connection
            .prepare("UPDATE jobs SET status = 'running', pid = ?, error = NULL, "
                     "started_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), "
                     "heartbeat_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), finished_at = NULL "
                     "WHERE id = ?")
            .bindAll(pid, id)
            .run();
    });
}

void JobRepository::updateProgress(std::int64_t id, std::string_view stage, double progress,
                                   std::optional<double> rate, std::string_view unit,
                                   std::optional<double> eta)
{
    writeTransaction(m_connection, [&] {
        m_connection
            .prepare("UPDATE jobs SET stage = ?, progress = ?, rate = ?, unit = ?, "
                     "eta_seconds = ?, heartbeat_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
                     "WHERE id = ?")
            .bindAll(stage, progress, rate, unit, eta, id)
            .run();
    });
}

void JobRepository::finish(std::int64_t id, JobStatus status, std::string_view error)
{
    writeTransaction(m_connection, [&] {
        m_connection
            .prepare("UPDATE jobs SET status = ?, error = ?, eta_seconds = NULL, "
                     "progress = CASE WHEN ? = 'succeeded' THEN 1 ELSE progress END, "
                     "finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE id = ?")
            .bindAll(jobStatusName(status),
                     error.empty() ? std::optional<std::string_view>()
                                   : std::optional<std::string_view>(error),
                     jobStatusName(status), id)
            .run();
    });
}

void JobRepository::appendLog(std::int64_t id, std::string_view level, std::string_view message)
{
    writeTransaction(m_connection, [&] {
        m_connection.prepare("INSERT INTO job_log(job_id, level, message) VALUES (?, ?, ?)")
            .bindAll(id, level, message)
            .run();
    });
}

void JobRepository::addMetric(std::int64_t id, std::string_view series, std::int64_t step,
                              std::optional<double> epoch, double value)
{
    writeTransaction(m_connection, [&] {
        m_connection
            .prepare("INSERT INTO job_metrics(job_id, series, step, epoch, value) "
                     "VALUES (?, ?, ?, ?, ?) ON CONFLICT(job_id, series, step) "
                     "DO UPDATE SET epoch = excluded.epoch, value = excluded.value")
            .bindAll(id, series, step, epoch, value)
            .run();
    });
}

std::optional<JobRecord> JobRepository::find(std::int64_t id)
{
    Statement st = m_connection.prepare(std::string(kSelectJobs) + "WHERE id = ?");
    st.bind(1, id);
    if (!st.step())
        return std::nullopt;
    return readJob(st);
}

std::vector<JobRecord> JobRepository::list()
{
    Statement st = m_connection.prepare(std::string(kSelectJobs) + "ORDER BY id DESC");
    std::vector<JobRecord> out;
    while (st.step())
        out.push_back(readJob(st));
    return out;
}

std::vector<MetricPoint> JobRepository::metrics(std::int64_t id, std::string_view series)
{
    Statement st = m_connection.prepare(
        "SELECT step, epoch, value FROM job_metrics WHERE job_id = ? AND series = ? ORDER BY step");
    st.bindAll(id, series);
    std::vector<MetricPoint> out;
    while (st.step())
        out.push_back({st.columnInt(0), st.columnOptionalDouble(1), st.columnDouble(2)});
    return out;
}

std::vector<std::string> JobRepository::metricSeries(std::int64_t id)
{
    Statement st = m_connection.prepare(
        "SELECT DISTINCT series FROM job_metrics WHERE job_id = ? ORDER BY series");
    st.bind(1, id);
    std::vector<std::string> out;
    while (st.step())
        out.push_back(st.columnText(0));
    return out;
}

std::vector<std::pair<std::string, std::string>> JobRepository::log(std::int64_t id,
                                                                    std::int64_t afterId)
{
    Statement st = m_connection.prepare(
        "SELECT level, message FROM job_log WHERE job_id = ? AND id > ? ORDER BY id");
    st.bindAll(id, afterId);
    std::vector<std::pair<std::string, std::string>> out;
    while (st.step())
        out.emplace_back(st.columnText(0), st.columnText(1));
    return out;
}

} // namespace hp::db
