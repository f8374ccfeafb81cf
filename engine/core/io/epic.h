// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

/// The participant and video of an EPIC-KITCHENS video id: "P01_11" -> {"P01", "P01_11"}.
struct EpicVideoName {
    std::string participant;
    std::string video;
};

/// Parses `P<digits>_<digits>` (EPIC-55 and EPIC-100 ids); nullopt for anything else.
std::optional<EpicVideoName> parseEpicVideoId(std::string_view text);

/// A row of EPIC_100_video_info.csv (reference 1c).
struct EpicVideoInfo {
    std::string videoId;
    double duration = 0; ///< seconds
    double fps = 0;
    int width = 0;
    int height = 0;
    std::int64_t line = 0;
};

/// Reads EPIC_100_video_info.csv (`video_id,duration,fps,resolution` with "1920x1080").
/// Throws core::FileError "path:line: reason" for a malformed row.
std::vector<EpicVideoInfo> readEpicVideoInfo(const std::filesystem::path& path);

/// An action segment of EPIC_100_{train,validation}.csv (reference 1c).
struct EpicNarration {
    std::string narrationId; ///< "P01_11_0"
    std::string participantId;
    std::string videoId;
    std::int64_t startFrame = 0; ///< 1-based EPIC frame numbers, inclusive
    std::int64_t stopFrame = 0;
    std::string narration;
    std::string verb;
    std::optional<std::int64_t> verbClass;
    std::string noun;
    std::optional<std::int64_t> nounClass;
    std::string allNouns; ///< as in the file: "['plate']"
    std::int64_t line = 0;
};

/// Reads a narration CSV. Needs the columns narration_id, video_id, start_frame, stop_frame;
/// participant_id, narration, verb, verb_class, noun, noun_class and all_nouns are read when
/// present. Throws core::FileError "path:line: reason" for a malformed row (a frame that is not
/// a positive integer, stop before start, a video id that is not an EPIC id).
std::vector<EpicNarration> readEpicNarrations(const std::filesystem::path& path);

/// A row of EPIC-STATES epic-states-annotations.csv (reference 4.1): the unnamed index column,
/// object, state (comma-separated, kept verbatim), file, split, pid.
struct EpicStatesRow {
    std::int64_t index = 0;
    std::string object;
    std::string state;
    std::string file;
    std::string split;
    std::string pid;
    std::int64_t line = 0;
};

/// Reads epic-states-annotations.csv; throws core::FileError "path:line: reason" (a missing
/// column, an index that is not an integer, an empty object, state or file, an unknown state
/// name, a split other than train/validation/test).
std::vector<EpicStatesRow> readEpicStatesCsv(const std::filesystem::path& path);

/// The 10 EPIC-STATES state names, sorted (class indices 0..9: close, cooked, cut, inhand,
/// open, outofhand, peeled, raw, unpeeled, whole).
const std::vector<std::string>& epicStateNames();

} // namespace hp::core
