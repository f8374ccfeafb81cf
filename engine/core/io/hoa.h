// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace hp::core {

/// Decodes one serialized `model.detections.Detections` message (reference 1a, proto3):
/// video_id (1, string), frame_number (2, int32), hands (3, repeated HandDetection), objects
/// (4, repeated ObjectDetection); HandDetection = bbox (1), score (2, float), state (3, enum),
/// object_offset (4, FloatVector), side (5, enum); BBox = left, top, right, bottom (floats
/// 1-4). Absent fields keep their defaults, unknown fields are skipped, a repeated singular
/// field keeps the last value (sub-messages merge), as protobuf parsers do.
///
/// Throws core::Error with the reason and byte offset for bad varints, truncation, lengths past
/// the end, a known field with the wrong wire type, or an enum value outside HandState/HandSide;
/// the caller adds the file and frame. Does not validate boxes (see checkDetections).
/// Thread-safe.
FrameDetections decodeDetections(std::span<const std::byte> bytes);

/// Serializes `frame` exactly as Python protobuf does: fields in number order, proto3
/// defaults (0, empty string, enum 0) omitted, floats as fixed32, `bbox` and `object_offset`
/// always present (the HOA converter always sets them). Box coordinates are stored as float32.
std::string encodeDetections(const FrameDetections& frame);

/// The per-frame message bytes of an HOA pickle (a Python list of `bytes`), verbatim; entry i is
/// frame number i + 1. Throws core::FileError "path: reason" when the file is not such a
/// pickle (or a refused one).
std::vector<std::string> readHoaPickleRaw(const std::filesystem::path& path);

/// readHoaPickleRaw() decoded with decodeDetections(). Errors name the file and the frame:
/// "path: frame 12 (index 11): truncated varint (at byte 7)".
std::vector<FrameDetections> readHoaPickle(const std::filesystem::path& path);

/// Writes `frames` as an HOA pickle that Python's `pickle.load` reads as a list of `bytes`
/// (protocol 4), atomically (see writeFileAtomic). Throws core::FileError.
void writeHoaPickle(const std::filesystem::path& path, const std::vector<FrameDetections>& frames);

/// Problems found in detection boxes, counted per category. A box is counted once, under the
/// first problem that applies, in this order.
struct DetectionCheck {
    std::int64_t nonFinite = 0;      ///< a NaN or infinite coordinate, score or offset
    std::int64_t negative = 0;       ///< a coordinate below 0
    std::int64_t beyondOne = 0;      ///< a coordinate above 1 (HOA boxes are normalised to [0,1])
    std::int64_t inverted = 0;       ///< left > right or top > bottom
    std::int64_t firstBadFrame = -1; ///< 0-based list index of the first bad box, -1 if none
    std::string firstProblem;        ///< "hand 0: inverted box (0.5, 0.2, 0.4, 0.3)"

    bool ok() const noexcept { return firstBadFrame < 0; }
    std::int64_t total() const noexcept { return nonFinite + negative + beyondOne + inverted; }
    /// "3 bad boxes (1 NaN/inf, 2 inverted); first at frame index 17: hand 0: ..." or "".
    std::string summary() const;
};

/// Adds the problems of every hand and object box of `frame` (list index `frameIndex`) to
/// `check`.
void checkDetections(const FrameDetections& frame, std::int64_t frameIndex, DetectionCheck& check);

} // namespace hp::core
