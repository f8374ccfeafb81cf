// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// One row of epic-states-annotations.csv (reference §4.1): the unnamed index, object, state
/// (comma-separated, written as stored), crop file, split and participant.
struct EpicStatesCsvRow {
    std::int64_t index = 0;
    std::string object;
    std::string states;
    std::string file;
    std::string split;
    std::string pid;
};

/// The header line of epic-states-annotations.csv.
inline constexpr std::string_view kEpicStatesCsvHeader = ",object,state,file,split,pid\n";

/// The CSV line of `row` as the released file writes it (pandas to_csv: minimal quoting, LF
/// line end). Thread-safe.
std::string epicStatesCsvLine(const EpicStatesCsvRow& row);

/// The CSV text of `rows` exactly as the released file is written: kEpicStatesCsvHeader and
/// one epicStatesCsvLine() per row. Thread-safe.
std::string epicStatesCsv(std::span<const EpicStatesCsvRow> rows);

/// The epic-states.json entry of a crop that was not imported (a mined or drawn crop), with
/// the released keys in their order: noun_class, noun, participant_id, video_id, frame,
/// bounding_boxes (a Python list of EPIC (top, left, height, width) boxes, as a string) and
/// bb_epicstates ([l, t, r, b] full-resolution pixels). `nounClass` is null when unknown.
nlohmann::ordered_json epicStatesEntry(std::optional<std::int64_t> nounClass, std::string_view noun,
                                       std::string_view participant, std::string_view video,
                                       std::int64_t frame,
                                       std::span<const std::array<std::int64_t, 4>> epicBoxes,
                                       const std::array<std::int64_t, 4>& cropBox);

/// The EPIC-STATES crop box of an object box (§4.1): the square of side 1.2 * max(h, w) around
/// the box centre, its left/top rounded up and right/bottom down, clipped to the pixels of a
/// `width` x `height` frame ([0, width-1] x [0, height-1]); this rule gives the released
/// bb_epicstates of every single-box 1920x1080 entry. `box` is [l, t, r, b] in pixels.
std::array<std::int64_t, 4> epicStatesCropBox(const std::array<double, 4>& box, int width,
                                              int height);

/// What an EPIC-STATES crop name says: "00023481_P07_09_17041_17521_0_-2_4.jpg" is crop 4 of
/// the track "00023481_P07_09_17041_17521_0_-2" of video P07_09 (the released crops of one
/// track share the name up to the last "_"; their frames increase with the index).
struct EpicStatesCropName {
    std::string video; ///< "P07_09", empty when the name has no EPIC video id
    std::string track; ///< the name without "_<index>.jpg", empty when it has no index
    std::optional<std::int64_t> index;
};
EpicStatesCropName parseEpicStatesCropName(std::string_view file);

/// One member `"file": entry` of epic-states.json with the separator before it (none for the
/// first member, ", " after): `entry` is already serialised as Python's json.dumps writes it
/// (pythonJsonDumps(), or the text stored at import) and is spliced in verbatim. The object
/// opens with "{" and closes with "}".
std::string epicStatesJsonMember(std::string_view file, std::string_view entry, bool first);

/// epic-states.json: an object keyed by crop file, in the order of `entries`, made of
/// epicStatesJsonMember()s. Throws InvalidArgument when a file is listed twice.
std::string epicStatesJson(std::span<const std::pair<std::string, std::string>> entries);

} // namespace hp::core
