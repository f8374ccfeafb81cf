// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hp::db {

class Connection;

/// One stored evaluation run (table eval_runs), with the model it names (table models).
struct EvalRunRecord {
    std::int64_t id = 0;
    std::string benchmark; ///< 'roi', 'gao' or 'states'
    std::string split;     ///< 'val' or 'test'
    std::optional<std::int64_t> modelId;
    std::optional<std::int64_t> jobId;
    std::string modelName; ///< empty without a model
    std::string modelPath; ///< as stored (relative to the project folder), empty without one
    std::string inputs;    ///< JSON text: prediction folder, ground truth, options
    std::string result;    ///< JSON text, as `handprobe eval ... --json` prints it
    std::string createdAt; ///< ISO-8601 UTC
};

/// What a new run stores; ids are optional links.
struct NewEvalRun {
    std::string benchmark;
    std::string split;
    std::string inputs = "{}";
    std::string result;
    std::optional<std::int64_t> modelId = std::nullopt;
    std::optional<std::int64_t> jobId = std::nullopt;
};

/// One AP of a run: a state, a grasp or an EPIC-ROI category at one slack.
struct EvalApValue {
    std::string category;     ///< state name ('open'), grasp ('G01') or ROI category id ('1234')
    std::string variant;      ///< EPIC-ROI: the dilation in pixels ('0' or '20'); else empty
    std::optional<double> ap; ///< in [0, 1]; nullopt when the category had no positives

    friend bool operator==(const EvalApValue&, const EvalApValue&) = default;
};

/// The typed numbers of a run, read from its JSON.
struct EvalRunValues {
    /// What was evaluated, for table rows: the linked model's name, else the probe's model
    /// (EPIC-STATES, "checkpoint tsc+ohc (epoch 6), trunk"), else the predictions' folder name.
    std::string method;
    /// EPIC-STATES and GAO: the mean AP over the evaluated categories; nullopt for EPIC-ROI
    /// (its tables have no mean) or a run without one.
    std::optional<double> mAP;
    /// Per category in the result's order (ROI: category, then dilation), every stored AP.
    std::vector<EvalApValue> ap;
    /// The input files the numbers came from: (input name, absolute path) for every non-empty
    /// string of the inputs that names a file or folder (ground truth, predictions, labels,
    /// the curves file), in the inputs' key order.
    std::vector<std::pair<std::string, std::string>> sources;
    /// EPIC-ROI: the precision-recall curves file (`eval roi --curves`) when one was stored.
    std::string curvesFile;
};

/// Parses a run's stored JSON into its numbers. Throws core::InvalidArgument ("eval run N:
/// ...") when the result or inputs are not a JSON object. Pure; thread-safe.
EvalRunValues evalRunValues(const EvalRunRecord& run);

/// The evaluation runs of a project (migration 0001). add() is one short write transaction
/// of its own (so a headless `eval --project` and the GUI can share the file); reads see
/// committed rows. One repository per thread, like its Connection.
class EvalRunRepository {
public:
    explicit EvalRunRepository(Connection& connection)
        : m_connection(connection)
    {
    }

    /// Appends a run and returns its id. Throws db::Error (a benchmark other than roi, gao or
    /// states fails the table's CHECK; an unknown model or job id its foreign key).
    std::int64_t add(const NewEvalRun& run);
    /// Calls `visit` for every run in id order, one row at a time (bounded memory however
    /// many runs are stored).
    void forEach(const std::function<void(const EvalRunRecord&)>& visit);
    /// Every run of `benchmark` (all runs when empty), in id order.
    std::vector<EvalRunRecord> list(std::string_view benchmark = {});
    std::optional<EvalRunRecord> find(std::int64_t id);
    std::int64_t count();

private:
    Connection& m_connection;
};

} // namespace hp::db
