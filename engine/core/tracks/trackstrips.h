// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/box.h"
#include "core/tracks/handtracks.h"

#include <opencv2/core/mat.hpp>

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {

class Feedback;
class VideoReader;

/// Side of every crop in a strip, in pixels.
inline constexpr int kCropSize = 128;

/// The reference's strip name of segment `segment` of object track `trackIndex`
/// (reference 1d(i)): "<video>_01_<track>_<segment>", e.g. "P01_01_01_0_0".
std::string objectSegmentName(std::string_view video, int trackIndex, int segment);

/// A hand-track strip name: "<video>_<start>_<end>_<l|r>_<segment>", with the reference's
/// 0-based [start, end) span of the run (reference 1d(ii)).
std::string handSegmentName(std::string_view video, const HandTrack& track, int segment);

/// The crop of an object strip (reference §2.1 "Crops"): the normalised `box` times the frame
/// size, cut with Pillow's crop semantics (rounded, zero padding outside the frame) and resized
/// to 128x128 with Pillow's ANTIALIAS (Lanczos); bit-exact to Pillow (core/imaging). An empty
/// crop gives a black image. `frame` is 8-bit, 3 channels (any channel order).
cv::Mat stripCrop(const cv::Mat& frame, const Box& box);

/// The reference's `make_square` on a pixel box: side = max(w, h), same centre, clipped to
/// [0, width] x [0, height].
Box makeSquare(const Box& pixelBox, int width, int height) noexcept;

/// The crop of an ACP hand track (reference §2.2 "Crops"): the normalised `box` times the
/// frame size, made square (makeSquare), cut with Pillow's crop and resized to 128x128 with
/// Pillow's BICUBIC (its default filter in Pillow 8).
cv::Mat handTrackCrop(const cv::Mat& frame, const Box& box);

/// How one crop is made.
enum class CropStyle { Strip, HandTrack };

/// One strip image to render: `slots` crops side by side, 128*slots x 128, black where no
/// crop lands; written as a JPEG to `file`.
struct StripPlan {
    std::filesystem::path file;
    int slots = 0;
};

/// One crop: from video frame `frame`, into slot `slot` of strip `strip` (an index into the
/// plans).
struct CropJob {
    int frame = 0;
    int strip = 0;
    int slot = 0;
    Box box; ///< normalised
    CropStyle style = CropStyle::Strip;
};

struct CropPassStats {
    long long crops = 0;
    long long strips = 0;
    long long framesDecoded = 0; ///< from the first needed frame to the last, read or skipped
    double seconds = 0;          ///< wall time of the whole pass
};

/// JPEG quality of written strips.
inline constexpr int kStripJpegQuality = 90;

/// Renders every strip in one sequential decode pass over `video`: the jobs are sorted by
/// frame, the reader seeks once to the first needed frame and then only reads forward. A
/// strip's image exists only from its first crop to its last (then it is encoded and
/// written; its buffer then serves a later strip), so memory follows the strips open at a
/// time, not the video length. Frames are decoded on a second thread while crops are cut, so
/// the pass runs at decode speed; frames no crop needs are decoded but not converted
/// (VideoReader::skipNext). Crops are resized straight into their strip slot with one
/// PillowResizer, so repeated box sizes reuse their filter coefficients.
///
/// Throws FileError when the video ends before a needed frame or a strip cannot be written,
/// InvalidArgument when a job names a strip or slot outside the plans, CanceledError when
/// `feedback` is cancelled (polled per frame). Progress is reported in frames.
CropPassStats renderStrips(VideoReader& video, std::span<const StripPlan> strips,
                           std::vector<CropJob> jobs, Feedback& feedback);

} // namespace hp::core
