// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/eval/statesmetric.h"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// One EPIC-STATES sample: its crop file and state set (a row of the annotation CSV; the 21
/// files listed twice give two samples, as in the reference).
struct StatesSample {
    std::string file;
    StateSet states = 0;
};

/// The samples of one split of epic-states-annotations.csv, in file order. `split` is "val"
/// (the CSV's "validation"), "test" or "train". Throws FileError "path:line: reason" for a
/// malformed row (via io's readEpicStatesCsv), InvalidArgument for another split.
std::vector<StatesSample> readStatesSplit(const std::filesystem::path& labelsCsv,
                                          std::string_view split);

struct StatesReport {
    std::string split;
    std::int64_t samples = 0;
    StatesApResult result;
};

/// `handprobe eval states --scores`: AP per state with opposite-state negatives (see
/// statesAveragePrecision()) of precomputed scores. `scoresCsv` has a `file` column and one
/// column per state name (any order, extra columns ignored), a score per crop; every sample
/// of the split needs one. Throws FileError naming the file (and line) for missing columns,
/// non-numeric or NaN scores, a file listed twice with different scores, and samples without
/// scores (the first ones listed).
StatesReport evaluateStatesScores(const std::filesystem::path& labelsCsv,
                                  const std::filesystem::path& scoresCsv, std::string_view split);

/// `{"split", "samples", "ap": {"close": x, ...}, "mAP": m, "counts": {...}}` as
/// `handprobe eval states --json` prints it (skipped states are absent from "ap").
nlohmann::json statesReportJson(const StatesReport& report);

} // namespace hp::core
