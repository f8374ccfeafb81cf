// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/labels/epicstatesexport.h"

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {
struct EpicStatesRow;
class Feedback;
} // namespace hp::core

namespace hp::db {

class Connection;

/// An object crop to label (table state_crops): from an imported EPIC-STATES box, a mined
/// track, or a box drawn on a frame.
struct StateCropRecord {
    std::int64_t id = 0;
    std::string file; ///< unique crop name, "00023481_P07_09_17041_17521_0_-2_0.jpg"
    std::string category;
    std::string participant;
    std::string videoCode;
    std::optional<std::int64_t> frameNumber; ///< EPIC frame number (1-based)
    std::string split;                       ///< "train", "validation", "test" or empty
    std::optional<std::int64_t> segmentId;   ///< the mined track segment, when from one
    std::string trackKey; ///< crops of one track share it ("" when alone); see docs
    std::optional<std::int64_t> sampleIndex;        ///< place in the track
    std::optional<std::array<std::int64_t, 4>> box; ///< [l, t, r, b] full-resolution pixels
    std::string source = "{}"; ///< the epic-states.json entry as Python dumps it, or "{}"
    friend bool operator==(const StateCropRecord&, const StateCropRecord&) = default;
};

enum class ReviewStatus { Pending, Accepted, Rejected };
std::string_view reviewStatusName(ReviewStatus status) noexcept;
/// Throws core::InvalidArgument for text other than pending/accepted/rejected.
ReviewStatus parseReviewStatus(std::string_view text);

/// One label of a crop (table state_labels). A crop may hold several (the released CSV lists
/// 21 files twice); the newest is its current label.
struct StateLabelRecord {
    std::int64_t id = 0;
    std::int64_t cropId = 0;
    std::string uid;    ///< stable across copies of the project; assigned on insert when empty
    std::string states; ///< comma-separated, as typed or imported
    std::optional<std::int64_t> sourceRow; ///< row index in the imported CSV
    std::string annotator;
    std::string labelledAt; ///< ISO-8601 UTC; assigned on insert when empty
    ReviewStatus review = ReviewStatus::Pending;
    std::string reviewComment;
    std::string reviewer;
    std::string reviewedAt; ///< empty when not reviewed
    friend bool operator==(const StateLabelRecord&, const StateLabelRecord&) = default;
};

/// One applicable state of an object category and its key (table state_schema).
struct StateSchemaEntry {
    std::string category; ///< "*" is the schema of categories without entries of their own
    std::string state;
    std::string shortcut; ///< a QKeySequence string, "O"
    int position = 0;     ///< order of the buttons and of states in a label
    friend bool operator==(const StateSchemaEntry&, const StateSchemaEntry&) = default;
};

/// Which crops the work queue shows; empty strings match anything.
struct CropFilter {
    enum class Labelled { Any, Yes, No };
    std::string category{};
    std::string participant{};
    std::string split{};
    std::string trackKey{};
    Labelled labelled = Labelled::Any;
    /// Only crops whose current label has this review status.
    std::optional<ReviewStatus> review{};
};

/// A work-queue row: the crop, how many labels it has and its current (newest) one.
struct CropQueueRow {
    StateCropRecord crop;
    int labelCount = 0;
    std::optional<StateLabelRecord> label;
};

/// Labelling progress of one category: crops, labelled crops (a non-empty current label),
/// reviewed ones, and how many current labels hold each state.
struct CategoryProgress {
    std::int64_t crops = 0;
    std::int64_t labelled = 0;
    std::int64_t accepted = 0;
    std::int64_t rejected = 0;
    std::map<std::string, std::int64_t> states;
};

/// The crop-box data of an epic-states.json entry for importEpicStates().
struct EpicStatesCropEntry {
    std::string videoId;
    std::int64_t frame = 0;
    std::array<std::int64_t, 4> box{};
    std::string source; ///< the entry as Python's json.dumps writes it
};

struct EpicStatesImportCounts {
    std::int64_t labels = 0;  ///< label rows added
    std::int64_t crops = 0;   ///< crops added
    std::int64_t present = 0; ///< rows already imported (same crop and source row)
};

/// What `export states` wrote and left out.
struct EpicStatesExportCounts {
    std::int64_t rows = 0;         ///< CSV rows (labels) written
    std::int64_t crops = 0;        ///< epic-states.json entries (crops) written
    std::int64_t empty = 0;        ///< labels with no state (cleared) left out
    std::int64_t ambiguous = 0;    ///< labels marked ambiguous left out (as in the release)
    std::int64_t rejected = 0;     ///< labels rejected in review left out
    std::int64_t otherSplits = 0;  ///< labels of crops outside the requested split
    std::int64_t withoutEntry = 0; ///< crops without an epic-states.json entry (one is made)
};

/// Where exportEpicStates() sends what it exports, in export order; either may be empty.
struct EpicStatesExportSink {
    /// One epic-states-annotations.csv row per exported label.
    std::function<void(const core::EpicStatesCsvRow&)> row;
    /// The epic-states.json entry of a crop (as Python's json.dumps writes it), once per crop,
    /// in the order of its first exported row (as the released JSON is ordered).
    std::function<void(const std::string& file, const std::string& entry)> entry;
};

/// EPIC-STATES crops, labels and the label schema (migrations 0004, 0005): the one code path
/// for `import epic-states`, GUI edits, scripted edits, merges and exports. Writes run in the
/// caller's transaction (db::writeTransaction); one Connection per thread.
class LabelRepository {
public:
    explicit LabelRepository(Connection& connection)
        : m_connection(connection)
    {
    }

    // ---- schema
    /// Every schema entry ordered by category, then position.
    std::vector<StateSchemaEntry> schema();
    /// The entries of `category` by position, or those of "*" when it has none.
    std::vector<StateSchemaEntry> schemaFor(std::string_view category);
    /// Inserts or replaces the entry (category, state).
    void putSchemaEntry(const StateSchemaEntry& entry);
    void removeSchemaEntry(std::string_view category, std::string_view state);

    // ---- crops
    /// Inserts a crop; returns its id (also set in `crop`). Throws db::Error when the file
    /// name is taken.
    std::int64_t addCrop(StateCropRecord& crop);
    std::optional<StateCropRecord> crop(std::int64_t id);
    std::optional<StateCropRecord> cropByFile(std::string_view file);
    /// The crops of a track by sample index (for propagation along it).
    std::vector<StateCropRecord> trackCrops(std::string_view trackKey);
    /// The work queue: crops matching `filter` in id order, with their current labels.
    std::vector<CropQueueRow> queue(const CropFilter& filter);
    /// Distinct values of a crop column ("category", "participant", "split") for filters.
    std::vector<std::string> distinctValues(std::string_view column);

    // ---- labels
    std::vector<StateLabelRecord> labelsOf(std::int64_t cropId);
    std::optional<StateLabelRecord> label(std::int64_t id);
    std::optional<StateLabelRecord> labelByUid(std::string_view uid);
    /// Inserts `label` (with its id when non-zero, so an undone deletion comes back as it
    /// was); fills in id, uid and labelledAt. Returns the id.
    std::int64_t insertLabel(StateLabelRecord& label);
    /// Writes every field of the label with `label.id`; throws core::InvalidArgument when
    /// there is no such label.
    void updateLabel(const StateLabelRecord& label);
    void deleteLabel(std::int64_t id);
    /// Current label per category: progress counts (the "Progress" panel).
    std::map<std::string, CategoryProgress> progress();
    /// Every label with its crop, in export order: imported rows by source row, then the rest
    /// by crop and label id.
    std::vector<std::pair<StateCropRecord, StateLabelRecord>> allLabels();

    /// The export of every label (docs/annotation.md "Export"), streamed into `sink` from one
    /// query cursor (memory: one row, plus one id per crop to list each crop once): each
    /// label row becomes a CSV row with its states verbatim; imported rows keep their index,
    /// new ones are numbered after the largest; cleared, ambiguous and (unless
    /// `includeRejected`) rejected labels are left out; with `split` non-empty only crops of
    /// that split are written. An exception from the sink propagates.
    EpicStatesExportCounts exportEpicStates(const EpicStatesExportSink& sink,
                                            bool includeRejected = false,
                                            std::string_view split = {});

    /// The database's current time in the stored form ("2026-12-12T23:59:01.123Z").
    std::string now();

    /// Whether `kind`/`uid` ever had the version `content` (annotation_history, used by merge).
    bool hadVersion(std::string_view kind, std::string_view uid, std::string_view content);
    /// The merge fingerprint of a label's current version (the JSON array the history keeps).
    std::string labelContent(std::int64_t labelId);

    // ---- import
    /// Adds the rows of an epic-states-annotations.csv: a crop per new file (its box and
    /// source from `entryOf(file)` when given, else the video from the file name) and a label
    /// per row not yet imported (same crop and source row), states verbatim, annotator
    /// "epic-states". Polls `feedback` per row. Run it in one transaction.
    EpicStatesImportCounts importEpicStates(
        std::span<const core::EpicStatesRow> rows,
        const std::function<std::optional<EpicStatesCropEntry>(const std::string&)>& entryOf,
        core::Feedback& feedback);

private:
    /// Calls `visit` for every label with its crop in allLabels()' order, from one cursor.
    void
    forEachLabel(const std::function<void(const StateCropRecord&, const StateLabelRecord&)>& visit);

    Connection& m_connection;
};

} // namespace hp::db
