// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/labelrepository.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/io/epic.h"
#include "core/labels/epicstatesexport.h"
#include "core/labels/pythonjson.h"
#include "core/labels/statelabel.h"
#include "db/connection.h"

#include <nlohmann/json.hpp>

#include <unordered_set>

namespace hp::db {
namespace {

constexpr const char* kCropColumns =
    "c.id, c.file, c.category, c.participant, c.video_code, c.frame_number, c.split, "
    "c.segment_id, c.track_key, c.sample_index, c.box_l, c.box_t, c.box_r, c.box_b, c.source";
constexpr int kCropColumnCount = 15;
constexpr const char* kLabelColumns =
    "l.id, l.crop_id, l.uid, l.states, l.source_row, l.annotator, l.labelled_at, "
    "l.review_status, l.review_comment, l.reviewer, l.reviewed_at";
/// The merge fingerprint; the same expression as the history triggers of migration 0005.
constexpr const char* kLabelContent =
    "json_array(states, annotator, labelled_at, review_status, review_comment, reviewer, "
    "reviewed_at)";

StateCropRecord readCrop(const Statement& st, int at = 0)
{
    StateCropRecord c;
    c.id = st.columnInt(at);
    c.file = st.columnText(at + 1);
    c.category = st.columnText(at + 2);
    c.participant = st.columnText(at + 3);
    c.videoCode = st.columnText(at + 4);
    c.frameNumber = st.columnOptionalInt(at + 5);
    c.split = st.columnText(at + 6);
    c.segmentId = st.columnOptionalInt(at + 7);
    c.trackKey = st.columnText(at + 8);
    c.sampleIndex = st.columnOptionalInt(at + 9);
    if (!st.isNull(at + 10))
        c.box = std::array<std::int64_t, 4>{st.columnInt(at + 10), st.columnInt(at + 11),
                                            st.columnInt(at + 12), st.columnInt(at + 13)};
    c.source = st.columnText(at + 14);
    return c;
}

StateLabelRecord readLabel(const Statement& st, int at = 0)
{
    StateLabelRecord l;
    l.id = st.columnInt(at);
    l.cropId = st.columnInt(at + 1);
    l.uid = st.columnText(at + 2);
    l.states = st.columnText(at + 3);
    l.sourceRow = st.columnOptionalInt(at + 4);
    l.annotator = st.columnText(at + 5);
    l.labelledAt = st.columnText(at + 6);
    l.review = parseReviewStatus(st.columnText(at + 7));
    l.reviewComment = st.columnText(at + 8);
    l.reviewer = st.columnText(at + 9);
    l.reviewedAt = st.columnText(at + 10);
    return l;
}

std::optional<std::string> optionalText(const std::string& text)
{
    return text.empty() ? std::nullopt : std::optional(text);
}

std::vector<StateLabelRecord> readLabels(Statement& st)
{
    std::vector<StateLabelRecord> out;
    while (st.step())
        out.push_back(readLabel(st));
    return out;
}

} // namespace

std::string_view reviewStatusName(ReviewStatus status) noexcept
{
    switch (status) {
    case ReviewStatus::Pending:
        return "pending";
    case ReviewStatus::Accepted:
        return "accepted";
    case ReviewStatus::Rejected:
        return "rejected";
    }
    return "pending";
}

ReviewStatus parseReviewStatus(std::string_view text)
{
    for (ReviewStatus s : {ReviewStatus::Pending, ReviewStatus::Accepted, ReviewStatus::Rejected})
        if (reviewStatusName(s) == text)
            return s;
    throw core::InvalidArgument("review status", core::str("'", core::printable(text),
                                                           "' is not pending/accepted/rejected"));
}

// ---- schema --------------------------------------------------------------------------------

std::vector<StateSchemaEntry> LabelRepository::schema()
{
    Statement st = m_connection.prepare(
        "SELECT category, state, shortcut, position FROM state_schema ORDER BY category, position, "
        "state");
    std::vector<StateSchemaEntry> out;
    while (st.step())
        out.push_back({st.columnText(0), st.columnText(1), st.columnText(2), int(st.columnInt(3))});
    return out;
}

std::vector<StateSchemaEntry> LabelRepository::schemaFor(std::string_view category)
{
    Statement st = m_connection.prepare(
        "SELECT category, state, shortcut, position FROM state_schema WHERE category = "
        "(CASE WHEN EXISTS (SELECT 1 FROM state_schema WHERE category = ?1) THEN ?1 ELSE '*' END) "
        "ORDER BY position, state");
    st.bind(1, category);
    std::vector<StateSchemaEntry> out;
    while (st.step())
        out.push_back({st.columnText(0), st.columnText(1), st.columnText(2), int(st.columnInt(3))});
    return out;
}

void LabelRepository::putSchemaEntry(const StateSchemaEntry& e)
{
    m_connection
        .prepare(
            "INSERT INTO state_schema(category, state, shortcut, position) VALUES (?, ?, ?, ?) "
            "ON CONFLICT(category, state) DO UPDATE SET shortcut = excluded.shortcut, "
            "position = excluded.position")
        .bindAll(e.category, e.state, e.shortcut, std::int64_t(e.position))
        .run();
}

void LabelRepository::removeSchemaEntry(std::string_view category, std::string_view state)
{
    m_connection.prepare("DELETE FROM state_schema WHERE category = ? AND state = ?")
        .bindAll(category, state)
        .run();
}

// ---- crops ---------------------------------------------------------------------------------

std::int64_t LabelRepository::addCrop(StateCropRecord& c)
{
    Statement st = m_connection.prepare(
        "INSERT INTO state_crops(file, category, participant, video_code, frame_number, split, "
        "segment_id, track_key, sample_index, box_l, box_t, box_r, box_b, source) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    st.bindAll(c.file, c.category, c.participant, c.videoCode, c.frameNumber, c.split, c.segmentId,
               c.trackKey, c.sampleIndex);
    for (int k = 0; k < 4; ++k)
        st.bind(10 + k, c.box ? std::optional((*c.box)[std::size_t(k)]) : std::nullopt);
    st.bind(14, c.source.empty() ? std::string("{}") : c.source);
    st.run();
    c.id = m_connection.lastInsertId();
    return c.id;
}

std::optional<StateCropRecord> LabelRepository::crop(std::int64_t id)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kCropColumns, " FROM state_crops c WHERE c.id = ?"));
    st.bind(1, id);
    return st.step() ? std::optional(readCrop(st)) : std::nullopt;
}

std::optional<StateCropRecord> LabelRepository::cropByFile(std::string_view file)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kCropColumns, " FROM state_crops c WHERE c.file = ?"));
    st.bind(1, file);
    return st.step() ? std::optional(readCrop(st)) : std::nullopt;
}

std::vector<StateCropRecord> LabelRepository::trackCrops(std::string_view trackKey)
{
    std::vector<StateCropRecord> out;
    if (trackKey.empty())
        return out;
    Statement st = m_connection.prepare(core::str(
        "SELECT ", kCropColumns,
        " FROM state_crops c WHERE c.track_key = ? ORDER BY c.sample_index, c.frame_number, c.id"));
    st.bind(1, trackKey);
    while (st.step())
        out.push_back(readCrop(st));
    return out;
}

std::vector<CropQueueRow> LabelRepository::queue(const CropFilter& f)
{
    std::string sql = core::str(
        "SELECT ", kCropColumns, ", ", kLabelColumns,
        ", (SELECT count(*) FROM state_labels x WHERE x.crop_id = c.id) FROM state_crops c "
        "LEFT JOIN state_labels l ON l.id = (SELECT max(id) FROM state_labels y WHERE y.crop_id "
        "= c.id) WHERE (?1 = '' OR c.category = ?1) AND (?2 = '' OR c.participant = ?2) AND "
        "(?3 = '' OR c.split = ?3) AND (?4 = '' OR c.track_key = ?4)");
    if (f.labelled == CropFilter::Labelled::Yes)
        sql += " AND l.states IS NOT NULL AND l.states != ''";
    else if (f.labelled == CropFilter::Labelled::No)
        sql += " AND (l.states IS NULL OR l.states = '')";
    if (f.review)
        sql += " AND l.review_status = ?5";
    sql += " ORDER BY c.id";
    Statement st = m_connection.prepare(sql);
    st.bindAll(f.category, f.participant, f.split, f.trackKey);
    if (f.review)
        st.bind(5, reviewStatusName(*f.review));
    std::vector<CropQueueRow> out;
    while (st.step()) {
        CropQueueRow row;
        row.crop = readCrop(st);
        if (!st.isNull(kCropColumnCount))
            row.label = readLabel(st, kCropColumnCount);
        row.labelCount = int(st.columnInt(kCropColumnCount + 11));
        out.push_back(std::move(row));
    }
    return out;
}

std::vector<std::string> LabelRepository::distinctValues(std::string_view column)
{
    if (column != "category" && column != "participant" && column != "split")
        throw core::InvalidArgument("column", core::str("'", core::printable(column),
                                                        "' is not category/participant/split"));
    Statement st = m_connection.prepare(core::str("SELECT DISTINCT ", column,
                                                  " FROM state_crops "
                                                  "WHERE ",
                                                  column, " != '' ORDER BY 1"));
    std::vector<std::string> out;
    while (st.step())
        out.push_back(st.columnText(0));
    return out;
}

// ---- labels --------------------------------------------------------------------------------

std::vector<StateLabelRecord> LabelRepository::labelsOf(std::int64_t cropId)
{
    Statement st = m_connection.prepare(core::str(
        "SELECT ", kLabelColumns, " FROM state_labels l WHERE l.crop_id = ? ORDER BY l.id"));
    st.bind(1, cropId);
    return readLabels(st);
}

std::optional<StateLabelRecord> LabelRepository::label(std::int64_t id)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kLabelColumns, " FROM state_labels l WHERE l.id = ?"));
    st.bind(1, id);
    return st.step() ? std::optional(readLabel(st)) : std::nullopt;
}

std::optional<StateLabelRecord> LabelRepository::labelByUid(std::string_view uid)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kLabelColumns, " FROM state_labels l WHERE l.uid = ?"));
    st.bind(1, uid);
    return st.step() ? std::optional(readLabel(st)) : std::nullopt;
}

std::int64_t LabelRepository::insertLabel(StateLabelRecord& l)
{
    Statement st = m_connection.prepare(
        "INSERT INTO state_labels(id, crop_id, uid, states, source_row, annotator, labelled_at, "
        "review_status, review_comment, reviewer, reviewed_at) VALUES (?, ?, ?, ?, ?, ?, "
        "coalesce(?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now')), ?, ?, ?, ?)");
    st.bindAll(l.id ? std::optional(l.id) : std::nullopt, l.cropId, optionalText(l.uid), l.states,
               l.sourceRow, l.annotator, optionalText(l.labelledAt), reviewStatusName(l.review),
               l.reviewComment, l.reviewer, optionalText(l.reviewedAt));
    st.run();
    l.id = m_connection.lastInsertId();
    const auto stored = label(l.id);
    l.uid = stored->uid;
    l.labelledAt = stored->labelledAt;
    return l.id;
}

void LabelRepository::updateLabel(const StateLabelRecord& l)
{
    m_connection
        .prepare("UPDATE state_labels SET crop_id = ?, uid = coalesce(?, uid), states = ?, "
                 "source_row = ?, annotator = ?, labelled_at = coalesce(?, strftime('%Y-%m-%dT%H:"
                 "%M:%fZ', 'now')), review_status = ?, review_comment = ?, reviewer = ?, "
                 "reviewed_at = ? WHERE id = ?")
        .bindAll(l.cropId, optionalText(l.uid), l.states, l.sourceRow, l.annotator,
                 optionalText(l.labelledAt), reviewStatusName(l.review), l.reviewComment,
                 l.reviewer, optionalText(l.reviewedAt), l.id)
        .run();
    if (m_connection.changes() == 0)
        throw core::InvalidArgument("label", core::str("no label ", l.id));
}

void LabelRepository::deleteLabel(std::int64_t id)
{
    m_connection.prepare("DELETE FROM state_labels WHERE id = ?").bind(1, id).run();
}

std::map<std::string, CategoryProgress> LabelRepository::progress()
{
    Statement st = m_connection.prepare(
        "SELECT c.category, l.states, l.review_status FROM state_crops c LEFT JOIN state_labels l "
        "ON l.id = (SELECT max(id) FROM state_labels y WHERE y.crop_id = c.id)");
    std::map<std::string, CategoryProgress> out;
    while (st.step()) {
        CategoryProgress& p = out[st.columnText(0)];
        ++p.crops;
        const std::string states = st.columnText(1);
        if (states.empty())
            continue;
        ++p.labelled;
        const std::string review = st.columnText(2);
        p.accepted += review == "accepted";
        p.rejected += review == "rejected";
        for (const std::string& s : core::parseStateList(states))
            ++p.states[s];
    }
    return out;
}

void LabelRepository::forEachLabel(
    const std::function<void(const StateCropRecord&, const StateLabelRecord&)>& visit)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kCropColumns, ", ", kLabelColumns,
                  " FROM state_labels l JOIN state_crops c ON c.id = l.crop_id "
                  "ORDER BY l.source_row IS NULL, l.source_row, c.id, l.id"));
    while (st.step())
        visit(readCrop(st), readLabel(st, kCropColumnCount));
}

std::vector<std::pair<StateCropRecord, StateLabelRecord>> LabelRepository::allLabels()
{
    std::vector<std::pair<StateCropRecord, StateLabelRecord>> out;
    forEachLabel([&](const StateCropRecord& crop, const StateLabelRecord& label) {
        out.emplace_back(crop, label);
    });
    return out;
}

EpicStatesExportCounts LabelRepository::exportEpicStates(const EpicStatesExportSink& sink,
                                                         bool includeRejected,
                                                         std::string_view split)
{
    EpicStatesExportCounts out;
    // New rows are numbered after the largest imported index (of every label, exported or not).
    std::int64_t next = 0;
    {
        Statement st = m_connection.prepare("SELECT MAX(source_row) FROM state_labels");
        if (st.step() && !st.isNull(0))
            next = st.columnInt(0) + 1;
    }
    std::unordered_set<std::int64_t> written;
    forEachLabel([&](const StateCropRecord& crop, const StateLabelRecord& label) {
        const std::vector<std::string> states = core::parseStateList(label.states);
        const std::int64_t index = label.sourceRow ? *label.sourceRow : next++;
        if (!split.empty() && crop.split != split) {
            ++out.otherSplits;
            return;
        }
        if (states.empty()) {
            ++out.empty;
            return;
        }
        if (std::find(states.begin(), states.end(), core::kAmbiguousState) != states.end()) {
            ++out.ambiguous;
            return;
        }
        if (label.review == ReviewStatus::Rejected && !includeRejected) {
            ++out.rejected;
            return;
        }
        ++out.rows;
        if (sink.row)
            sink.row({index, crop.category, label.states, crop.file, crop.split, crop.participant});
        if (!written.insert(crop.id).second)
            return;
        ++out.crops;
        const bool noEntry = crop.source.empty() || crop.source == "{}";
        out.withoutEntry += noEntry;
        if (!sink.entry)
            return;
        if (noEntry) {
            const std::array<std::int64_t, 4> none{};
            sink.entry(crop.file, core::pythonJsonDumps(core::epicStatesEntry(
                                      std::nullopt, crop.category, crop.participant, crop.videoCode,
                                      crop.frameNumber.value_or(0), {}, crop.box.value_or(none))));
        } else {
            sink.entry(crop.file, crop.source);
        }
    });
    return out;
}

std::string LabelRepository::now()
{
    return m_connection.queryText("SELECT strftime('%Y-%m-%dT%H:%M:%fZ', 'now')");
}

bool LabelRepository::hadVersion(std::string_view kind, std::string_view uid,
                                 std::string_view content)
{
    Statement st = m_connection.prepare(
        "SELECT 1 FROM annotation_history WHERE kind = ? AND uid = ? AND content = ? LIMIT 1");
    st.bindAll(kind, uid, content);
    return st.step();
}

std::string LabelRepository::labelContent(std::int64_t labelId)
{
    Statement st = m_connection.prepare(
        core::str("SELECT ", kLabelContent, " FROM state_labels WHERE id = ?"));
    st.bind(1, labelId);
    return st.step() ? st.columnText(0) : std::string();
}

// ---- import --------------------------------------------------------------------------------

EpicStatesImportCounts LabelRepository::importEpicStates(
    std::span<const core::EpicStatesRow> rows,
    const std::function<std::optional<EpicStatesCropEntry>(const std::string&)>& entryOf,
    core::Feedback& feedback)
{
    EpicStatesImportCounts counts;
    Statement findCrop = m_connection.prepare("SELECT id FROM state_crops WHERE file = ?");
    Statement findLabel =
        m_connection.prepare("SELECT 1 FROM state_labels WHERE crop_id = ? AND source_row = ?");
    Statement addLabel = m_connection.prepare(
        "INSERT INTO state_labels(crop_id, states, source_row, annotator) VALUES (?, ?, ?, ?)");
    std::size_t done = 0;
    for (const core::EpicStatesRow& r : rows) {
        if (done++ % 256 == 0) {
            feedback.throwIfCanceled();
            feedback.setProgress(double(done), double(rows.size()), "rows");
        }
        std::int64_t cropId = 0;
        findCrop.bind(1, r.file);
        if (findCrop.step()) {
            cropId = findCrop.columnInt(0);
        } else {
            const core::EpicStatesCropName name = core::parseEpicStatesCropName(r.file);
            StateCropRecord c;
            c.file = r.file;
            c.category = r.object;
            c.participant = r.pid;
            c.split = r.split;
            c.trackKey = name.track;
            c.sampleIndex = name.index;
            c.videoCode = name.video;
            if (const auto entry = entryOf(r.file)) {
                c.videoCode = entry->videoId;
                c.frameNumber = entry->frame;
                c.box = entry->box;
                c.source = entry->source;
            }
            cropId = addCrop(c);
            ++counts.crops;
        }
        findCrop.reset();
        findLabel.bindAll(cropId, r.index);
        const bool exists = findLabel.step();
        findLabel.reset();
        if (exists) {
            ++counts.present;
            continue;
        }
        addLabel.bindAll(cropId, r.state, r.index, "epic-states").run();
        ++counts.labels;
    }
    return counts;
}

} // namespace hp::db
