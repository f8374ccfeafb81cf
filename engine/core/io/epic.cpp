// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/io/epic.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/io/csv.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace hp::core {
namespace {

bool allDigits(std::string_view s)
{
    return !s.empty() &&
           std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

/// Runs `parse` and turns its InvalidArgument into a FileError at the row's line.
template <typename F>
auto atRow(const CsvTable& table, const CsvRow& row, F parse)
{
    try {
        return parse();
    } catch (const InvalidArgument& e) {
        throw table.rowError(row, e.what());
    }
}

std::optional<std::int64_t> optionalInt(const std::string& text, const char* what)
{
    if (trim(text).empty())
        return std::nullopt;
    return parseInt(text, what);
}

} // namespace

std::optional<EpicVideoName> parseEpicVideoId(std::string_view text)
{
    const std::size_t underscore = text.find('_');
    if (text.size() < 4 || text[0] != 'P' || underscore == std::string_view::npos ||
        !allDigits(text.substr(1, underscore - 1)) || !allDigits(text.substr(underscore + 1)))
        return std::nullopt;
    return EpicVideoName{std::string(text.substr(0, underscore)), std::string(text)};
}

std::vector<EpicVideoInfo> readEpicVideoInfo(const std::filesystem::path& path)
{
    const CsvTable table = CsvTable::read(path);
    const std::size_t id = table.column("video_id"), duration = table.column("duration"),
                      fps = table.column("fps"), resolution = table.column("resolution");
    std::vector<EpicVideoInfo> out;
    for (const CsvRow& row : table.rows()) {
        EpicVideoInfo v = atRow(table, row, [&] {
            EpicVideoInfo info;
            info.videoId = row.fields[id];
            info.duration = parseDouble(row.fields[duration], "duration");
            info.fps = parseDouble(row.fields[fps], "fps");
            const auto wh = split(row.fields[resolution], 'x');
            if (wh.size() != 2)
                throw InvalidArgument("resolution", str("'", printable(row.fields[resolution]),
                                                        "' is not WIDTHxHEIGHT"));
            info.width = int(parseInt(wh[0], "resolution width"));
            info.height = int(parseInt(wh[1], "resolution height"));
            return info;
        });
        if (!parseEpicVideoId(v.videoId))
            throw table.rowError(row, str("'", printable(v.videoId), "' is not an EPIC video id"));
        if (!(v.fps > 0) || !std::isfinite(v.fps) || v.width <= 0 || v.height <= 0 ||
            !(v.duration >= 0))
            throw table.rowError(row, "fps, duration or resolution out of range");
        v.line = row.line;
        out.push_back(std::move(v));
    }
    return out;
}

std::vector<EpicNarration> readEpicNarrations(const std::filesystem::path& path)
{
    const CsvTable table = CsvTable::read(path);
    const std::size_t id = table.column("narration_id"), video = table.column("video_id"),
                      start = table.column("start_frame"), stop = table.column("stop_frame");
    auto optionalColumn = [&table](std::string_view name) -> std::optional<std::size_t> {
        const auto& h = table.header();
        const auto it = std::find(h.begin(), h.end(), name);
        return it == h.end() ? std::nullopt : std::optional(std::size_t(it - h.begin()));
    };
    const auto participant = optionalColumn("participant_id"),
               narration = optionalColumn("narration"), verb = optionalColumn("verb"),
               verbClass = optionalColumn("verb_class"), noun = optionalColumn("noun"),
               nounClass = optionalColumn("noun_class"), allNouns = optionalColumn("all_nouns");
    auto text = [](const CsvRow& row, const std::optional<std::size_t>& column) {
        return column ? row.fields[*column] : std::string();
    };
    std::vector<EpicNarration> out;
    for (const CsvRow& row : table.rows()) {
        EpicNarration n = atRow(table, row, [&] {
            EpicNarration r;
            r.narrationId = row.fields[id];
            r.videoId = row.fields[video];
            r.startFrame = parseInt(row.fields[start], "start_frame");
            r.stopFrame = parseInt(row.fields[stop], "stop_frame");
            r.verbClass =
                verbClass ? optionalInt(row.fields[*verbClass], "verb_class") : std::nullopt;
            r.nounClass =
                nounClass ? optionalInt(row.fields[*nounClass], "noun_class") : std::nullopt;
            return r;
        });
        const auto name = parseEpicVideoId(n.videoId);
        if (!name)
            throw table.rowError(row, str("'", printable(n.videoId), "' is not an EPIC video id"));
        if (n.narrationId.empty())
            throw table.rowError(row, "empty narration_id");
        if (n.startFrame < 1 || n.stopFrame < n.startFrame)
            throw table.rowError(
                row, str("frames ", n.startFrame, "..", n.stopFrame, " are not a 1-based range"));
        n.participantId = participant ? row.fields[*participant] : name->participant;
        n.narration = text(row, narration);
        n.verb = text(row, verb);
        n.noun = text(row, noun);
        n.allNouns = text(row, allNouns);
        n.line = row.line;
        out.push_back(std::move(n));
    }
    return out;
}

const std::vector<std::string>& epicStateNames()
{
    static const std::vector<std::string> kNames = {"close",    "cooked",    "cut",    "inhand",
                                                    "open",     "outofhand", "peeled", "raw",
                                                    "unpeeled", "whole"};
    return kNames;
}

std::vector<EpicStatesRow> readEpicStatesCsv(const std::filesystem::path& path)
{
    const CsvTable table = CsvTable::read(path);
    const std::size_t index = table.column(""), object = table.column("object"),
                      state = table.column("state"), file = table.column("file"),
                      split = table.column("split"), pid = table.column("pid");
    const auto& names = epicStateNames();
    std::vector<EpicStatesRow> out;
    for (const CsvRow& row : table.rows()) {
        EpicStatesRow r;
        r.index = atRow(table, row, [&] { return parseInt(row.fields[index], "index"); });
        r.object = row.fields[object];
        r.state = row.fields[state];
        r.file = row.fields[file];
        r.split = row.fields[split];
        r.pid = row.fields[pid];
        r.line = row.line;
        if (r.object.empty() || r.state.empty() || r.file.empty())
            throw table.rowError(row, "empty object, state or file");
        for (const std::string& s : hp::core::split(r.state, ','))
            if (std::find(names.begin(), names.end(), s) == names.end())
                throw table.rowError(row, str("unknown state '", printable(s), "'"));
        if (r.split != "train" && r.split != "validation" && r.split != "test")
            throw table.rowError(
                row, str("split '", printable(r.split), "' is not train, validation or test"));
        out.push_back(std::move(r));
    }
    return out;
}

} // namespace hp::core
