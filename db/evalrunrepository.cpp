// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/evalrunrepository.h"

#include "core/base/error.h"
#include "db/connection.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace hp::db {
namespace {

constexpr const char* kSelectEvalRuns =
    "SELECT r.id, r.benchmark, r.split, r.model_id, r.job_id, r.inputs, r.result, r.created_at, "
    "coalesce(m.name, ''), coalesce(m.path, '') FROM eval_runs r "
    "LEFT JOIN models m ON m.id = r.model_id ";

EvalRunRecord readRun(const Statement& st)
{
    EvalRunRecord r;
    r.id = st.columnInt(0);
    r.benchmark = st.columnText(1);
    r.split = st.columnText(2);
    r.modelId = st.columnOptionalInt(3);
    r.jobId = st.columnOptionalInt(4);
    r.inputs = st.columnText(5);
    r.result = st.columnText(6);
    r.createdAt = st.columnText(7);
    r.modelName = st.columnText(8);
    r.modelPath = st.columnText(9);
    return r;
}

nlohmann::json parseObject(const EvalRunRecord& run, const std::string& text, const char* column)
{
    nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object())
        throw core::InvalidArgument("eval run " + std::to_string(run.id),
                                    std::string(column) + " is not a JSON object");
    return j;
}

std::optional<double> number(const nlohmann::json& value)
{
    return value.is_number() ? std::optional<double>(value.get<double>()) : std::nullopt;
}

/// The last component of a path ("/x/heatmaps/roi/" -> "roi"), as `eval roi` names a method.
std::string folderName(const std::string& path)
{
    const std::filesystem::path p(path);
    return p.filename().empty() ? p.parent_path().filename().string() : p.filename().string();
}

} // namespace

EvalRunValues evalRunValues(const EvalRunRecord& run)
{
    const nlohmann::json result = parseObject(run, run.result, "result");
    const nlohmann::json inputs = parseObject(run, run.inputs, "inputs");
    EvalRunValues v;
    v.mAP = number(result.value("mAP", nlohmann::json()));
    if (const auto ap = result.find("ap"); ap != result.end() && ap->is_object()) {
        for (const auto& [category, value] : ap->items()) {
            if (value.is_object()) {
                for (const auto& [variant, x] : value.items())
                    v.ap.push_back({category, variant, number(x)});
            } else {
                v.ap.push_back({category, {}, number(value)});
            }
        }
    }
    for (const auto& [name, value] : inputs.items())
        if (value.is_string() && std::filesystem::path(value.get<std::string>()).is_absolute())
            v.sources.emplace_back(name, value.get<std::string>());
    v.curvesFile = inputs.value("curves", std::string());

    if (!run.modelName.empty())
        v.method = run.modelName;
    else if (const auto probe = result.find("probe"); probe != result.end() && probe->is_object() &&
                                                      probe->contains("model") &&
                                                      (*probe)["model"].is_string())
        v.method = (*probe)["model"].get<std::string>();
    else if (inputs.contains("pred") && inputs["pred"].is_string())
        v.method = folderName(inputs["pred"].get<std::string>());
    if (v.method.empty() && result.value("chance", false))
        v.method = "chance";
    return v;
}

std::int64_t EvalRunRepository::add(const NewEvalRun& run)
{
    std::int64_t id = 0;
    writeTransaction(m_connection, [&] {
        m_connection
            .prepare("INSERT INTO eval_runs (benchmark, split, model_id, job_id, inputs, result) "
                     "VALUES (?, ?, ?, ?, ?, ?)")
            .bindAll(run.benchmark, run.split, run.modelId, run.jobId, run.inputs, run.result)
            .run();
        id = m_connection.lastInsertId();
    });
    return id;
}

void EvalRunRepository::forEach(const std::function<void(const EvalRunRecord&)>& visit)
{
    Statement st = m_connection.prepare(std::string(kSelectEvalRuns) + "ORDER BY r.id");
    while (st.step())
        visit(readRun(st));
}

std::vector<EvalRunRecord> EvalRunRepository::list(std::string_view benchmark)
{
    std::vector<EvalRunRecord> runs;
    Statement st = m_connection.prepare(std::string(kSelectEvalRuns) +
                                        "WHERE ?1 = '' OR r.benchmark = ?1 ORDER BY r.id");
    st.bind(1, std::string(benchmark)); // an empty view may have no data: it would bind NULL
    while (st.step())
        runs.push_back(readRun(st));
    return runs;
}

std::optional<EvalRunRecord> EvalRunRepository::find(std::int64_t id)
{
    Statement st = m_connection.prepare(std::string(kSelectEvalRuns) + "WHERE r.id = ?");
    st.bind(1, id);
    if (!st.step())
        return std::nullopt;
    return readRun(st);
}

std::int64_t EvalRunRepository::count()
{
    return m_connection.queryInt("SELECT count(*) FROM eval_runs");
}

} // namespace hp::db
