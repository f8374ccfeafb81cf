// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/tracks/acpframes.h"
#include "core/tracks/handtracks.h"
#include "core/tracks/minedtrack.h"

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace hp::core {

/// Packed little-endian blobs for the mined-track columns of the project (migration 0003):
/// each starts with a 4-byte tag and a version, then a count and fixed-size records, so a
/// reader can check the size before it allocates anything. Decoders throw core::Error naming
/// the blob kind and the problem ("track samples: 12 bytes left for 3 records of 181"); the
/// caller adds the row. Pure; thread-safe.

/// tracks.entries of an object track: every [frame, object] entry and the last detection.
std::string encodeTrackEntries(const ObjectTrack& track);
/// Fills entries and last of `track`.
void decodeTrackEntries(std::span<const std::byte> blob, ObjectTrack& track);

/// tracks.samples of an object track: every sample (raw and smoothed boxes, the hand).
std::string encodeTrackSamples(std::span<const ObjectTrackSample> samples);
std::vector<ObjectTrackSample> decodeTrackSamples(std::span<const std::byte> blob);

/// tracks.entries of a hand track: per frame of [start, end), the smoothed box and score and
/// the raw hand and object indices.
std::string encodeHandTrackFrames(const HandTrack& track);
/// Fills boxes, scores, hands and objects of `track`; throws when the count is not
/// track.end - track.start.
void decodeHandTrackFrames(std::span<const std::byte> blob, HandTrack& track);

/// acp_frames.data: the two hands and the frame's objects of one AcpFrame (frame excluded).
std::string encodeAcpFrame(const AcpFrame& frame);
AcpFrame decodeAcpFrame(std::span<const std::byte> blob, int frameIndex);

} // namespace hp::core
