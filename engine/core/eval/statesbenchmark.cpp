// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/eval/statesbenchmark.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/io/csv.h"
#include "core/io/epic.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <unordered_map>

namespace hp::core {

std::vector<StatesSample> readStatesSplit(const std::filesystem::path& labelsCsv,
                                          std::string_view split)
{
    if (split != "val" && split != "test" && split != "train")
        throw InvalidArgument("--split",
                              str("expected val, test or train, got '", printable(split), "'"));
    const std::string_view csvSplit = split == "val" ? "validation" : split;
    std::vector<StatesSample> samples;
    for (const EpicStatesRow& row : readEpicStatesCsv(labelsCsv)) {
        if (row.split != csvSplit)
            continue;
        StatesSample s{row.file, 0};
        for (const std::string& name : core::split(row.state, ',')) {
            const std::optional<ObjectState> state = parseStateName(trim(name));
            if (!state) // readEpicStatesCsv has checked the names already
                throw FileError(labelsCsv,
                                str(row.line, ": unknown state '", printable(name), "'"));
            s.states |= stateBit(*state);
        }
        samples.push_back(std::move(s));
    }
    if (samples.empty())
        throw FileError(labelsCsv, str("no rows of the ", csvSplit, " split"));
    return samples;
}

StatesReport evaluateStatesScores(const std::filesystem::path& labelsCsv,
                                  const std::filesystem::path& scoresCsv, std::string_view split)
{
    const std::vector<StatesSample> samples = readStatesSplit(labelsCsv, split);
    const CsvTable table = CsvTable::read(scoresCsv);
    const std::size_t fileColumn = table.column("file");
    std::array<std::size_t, kObjectStateCount> columns{};
    for (std::size_t k = 0; k < kObjectStateCount; ++k)
        columns[k] = table.column(stateName(ObjectState(k)));

    using Scores = std::array<double, kObjectStateCount>;
    std::unordered_map<std::string, Scores> byFile;
    for (const CsvRow& row : table.rows()) {
        Scores scores{};
        for (std::size_t k = 0; k < kObjectStateCount; ++k) {
            const std::string& text = row.fields[columns[k]];
            try {
                scores[k] = parseDouble(text, stateName(ObjectState(k)));
            } catch (const InvalidArgument& e) {
                throw table.rowError(row, e.what());
            }
            if (!std::isfinite(scores[k]))
                throw table.rowError(row, str(stateName(ObjectState(k)), ": score is ", text));
        }
        const auto [it, inserted] = byFile.emplace(row.fields[fileColumn], scores);
        if (!inserted && it->second != scores)
            throw table.rowError(row, "file " + printable(row.fields[fileColumn]) +
                                          " appears twice with different scores");
    }

    std::vector<StateSet> labels;
    std::vector<double> scores;
    std::vector<std::string> missing;
    for (const StatesSample& s : samples) {
        const auto it = byFile.find(s.file);
        if (it == byFile.end()) {
            missing.push_back(s.file);
            continue;
        }
        labels.push_back(s.states);
        scores.insert(scores.end(), it->second.begin(), it->second.end());
    }
    if (!missing.empty()) {
        const std::size_t shown = std::min<std::size_t>(missing.size(), 5);
        throw FileError(
            scoresCsv,
            str("no scores for ", missing.size(), " of the ", samples.size(), " ", split,
                " crops: ", join({missing.begin(), missing.begin() + std::ptrdiff_t(shown)}, ", "),
                missing.size() > shown ? ", ..." : ""));
    }
    return {std::string(split), std::int64_t(labels.size()),
            statesAveragePrecision(labels, scores)};
}

nlohmann::json statesReportJson(const StatesReport& report)
{
    nlohmann::json ap = nlohmann::json::object();
    nlohmann::json counts = nlohmann::json::object();
    for (std::size_t k = 0; k < kObjectStateCount; ++k) {
        const StateAp& s = report.result.states[k];
        const std::string name(stateName(ObjectState(k)));
        if (s.ap)
            ap[name] = *s.ap;
        counts[name] = {{"positives", s.positives}, {"negatives", s.negatives}};
    }
    return {{"split", report.split},
            {"samples", report.samples},
            {"ap", ap},
            {"mAP", report.result.mAP ? nlohmann::json(*report.result.mAP) : nlohmann::json()},
            {"counts", counts}};
}

} // namespace hp::core
