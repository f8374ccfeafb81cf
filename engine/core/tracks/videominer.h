// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/tracks/acpframes.h"
#include "core/tracks/handtracks.h"
#include "core/tracks/minedtrack.h"
#include "core/tracks/quirks.h"
#include "core/tracks/sanitize.h"
#include "core/tracks/trackstrips.h"
#include "core/video/videoreader.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hp::core {

class Feedback;

/// Which results `mineVideo` computes.
struct MiningSelection {
    bool objects = true;   ///< object-of-interaction tracks (§2.1)
    bool hands = true;     ///< ACP hand tracks (§2.2)
    bool acpFrames = true; ///< ACP per-frame metadata (§2.3)
};

struct MiningOptions {
    Quirks quirks;              ///< Quirks::fixed() for `--fix-quirks`
    bool crops = true;          ///< render strips (false: `--no-crops`)
    bool acpContactOnly = true; ///< the reference's `--contact`
};

/// One video to mine.
struct VideoMiningInput {
    std::string code;                        ///< 'P01_01'
    double fps = 0;                          ///< decides the sample rates
    int width = 0;                           ///< video size in pixels (hand tracks match
    int height = 0;                          ///< hands to objects in pixels)
    std::int64_t videoFrames = 0;            ///< frames of the video; 0 when unknown
    std::vector<FrameDetections> detections; ///< by 0-based HOA index, no gaps
    std::filesystem::path videoPath;         ///< file or frame folder, for crops
    VideoOpenOptions videoOptions;
    std::filesystem::path stripDir; ///< a new folder for this run's strips
};

/// The strips of one segment of a track. Strip paths are relative to the run's stripDir
/// ("objects/P01_01_01_0_0.jpg"), empty when not rendered (no crops, or no hand in the
/// segment for a hand strip).
struct SegmentStrips {
    std::string name;
    SampleRange range; ///< over the track's samples
    int handCount = 0; ///< samples of the range with a hand (object tracks)
    std::string objectStrip;
    std::string handStrip;
};

struct VideoMiningResult {
    std::vector<MinedObjectTrack> objectTracks;             ///< in completion order
    std::vector<std::vector<SegmentStrips>> objectSegments; ///< per object track
    std::vector<HandTrack> handTracks;
    std::vector<std::vector<SegmentStrips>> handSegments; ///< per hand track
    std::vector<AcpFrame> acpFrames;

    std::int64_t detectionFrames = 0; ///< detection frames given
    std::int64_t minedFrames = 0;     ///< frames mined (the overlap with the video)
    DetectionCleanup cleanup;         ///< boxes clipped or rejected
    CropPassStats crops;
    double seconds = 0;
    std::vector<std::string> warnings; ///< one line each, naming the video
};

/// Strip folders below the run's stripDir.
inline constexpr const char* kObjectStripFolder = "objects";
inline constexpr const char* kHandStripFolder = "hands";
inline constexpr const char* kHandTrackStripFolder = "handtracks";

/// Maximum samples per hand-track strip (like object segments; hand tracks drop no tail).
inline constexpr int kHandTrackSegmentLength = 256;

/// Mines one video: sanitizeDetections, then the selected results, then (with crops) one
/// sequential decode pass that renders every strip: per object-track segment an object strip
/// and, when a sample of it has a hand, a hand strip (stripCrop of the smoothed boxes, black
/// where no hand); per hand track strips of its sampled frames (handTrackCrop), split every
/// 256 samples.
///
/// When the detections and the video disagree on the frame count, the overlap is mined and a
/// warning says so. Throws FileError when the video cannot be opened or decoded (only when
/// crops are rendered), InvalidArgument for a non-positive fps or size, CanceledError.
/// Thread-safe for different inputs (one call per video and thread).
VideoMiningResult mineVideo(VideoMiningInput input, const MiningSelection& selection,
                            const MiningOptions& options, Feedback& feedback);

} // namespace hp::core
