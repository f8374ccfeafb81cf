// SPDX-License-Identifier: GPL-3.0-or-later
// ACP training data generation (reference §5.1, `data/Hands.py`): from one frame with its
// contact hands and objects, one context patch with the square hidden, the target mask of the
// square and, for hand patches, the hand crop the grasp label comes from. Torch-free.
#pragma once

#include "core/geom/box.h"
#include "core/geom/detections.h"
#include "core/tracks/acpframes.h"
#include "ml/acp/acpgeometry.h"

#include <opencv2/core/mat.hpp>

#include <optional>
#include <string_view>

namespace hp::ml {

class SampleRng;

/// The switches of the paper's ablations (Table S4) and the constants of §5.1.
struct AcpSamplingOptions {
    ContextLayout context = ContextLayout::BottomCentre; ///< Centre: --symmetric-context
    bool hideHand = true;   ///< zero the mask block of the input (--no-hand-hiding: false)
    bool useObjects = true; ///< --no-object: no object patches, objects not in the target
    /// --no-hand: the ROI-only sampler of nohands.yaml (§5.4): patches from objects only (half
    /// inside an object, half anywhere with object-scaled sizes), hands not in the target and
    /// no grasp input.
    bool useHands = true;
    bool motionBlur = true;     ///< imgaug MotionBlur(k = 3..10) on half of the frames
    bool flip = true;           ///< horizontal flip of half of the frames
    double objectScore = 0.8;   ///< objects are kept when their score is > this
    double maxObjectSide = 150; ///< ... and their width and height are < this (pixels)
    double minObjectPatch = 20; ///< object patches need width and height > this (pixels)
};

/// How a patch was chosen.
enum class PatchKind {
    HandPositive, ///< centred on a hand (v > 0)
    HandNegative, ///< anywhere in the frame, hand-sized (v <= 0)
    Object,       ///< inside an object box
    Random,       ///< --no-hand: anywhere, object-sized
};

std::string_view patchKindName(PatchKind kind) noexcept;

/// One training sample. Images are RGB (R first), 8-bit.
struct AcpSample {
    cv::Mat input;  ///< 128x128 CV_8UC3: the context resized (ANTIALIAS), the block zeroed
    cv::Mat target; ///< 64x64 CV_8UC1 of 0/1: the mask inside the square (NEAREST)
    /// 128x128 CV_8UC3 grasp input (hand positives only, flipped when it is the left hand);
    /// empty otherwise.
    cv::Mat hand;
    bool handSampled = false;
    PatchKind kind = PatchKind::HandPositive;
    core::HandSide side = core::HandSide::Right; ///< the hand a hand patch was drawn around
    bool flipped = false;
    bool blurred = false;
    core::Box square;  ///< pixels of the (flipped) frame
    core::Box context; ///< pixels of the (flipped) frame
};

/// The boxes of a frame in pixels after the object filter (score, size) of §5.1 step 2.
struct AcpFrameBoxes {
    std::optional<core::Box> leftHand;
    std::optional<core::Box> rightHand;
    std::vector<core::Box> objects;
};
AcpFrameBoxes acpFrameBoxes(const core::AcpFrame& frame, int width, int height,
                            const AcpSamplingOptions& options);

/// The 255/0 target mask of §5.1 step 6 (image-sized CV_8UC1): rows [int(t), int(b)) x cols
/// [int(l), int(r)) of every box, clipped to the image.
cv::Mat acpTargetMask(const AcpFrameBoxes& boxes, int width, int height, bool withHands,
                      bool withObjects);

/// The network input of a square (§5.1 steps 8-9, §5.7): the context box cut from `image`
/// with Pillow's crop (rounded, zero padded), resized to 128x128 with ANTIALIAS, and the mask
/// block zeroed when `hide`. `image` CV_8UC3. Thread-safe.
cv::Mat acpContextInput(const cv::Mat& image, const core::Box& square, ContextLayout layout,
                        bool hide = true);

/// imgaug `MotionBlur(k=(3,10))`: a k x k line kernel (k uniform in 3..10) with weights
/// linspace(d, 1 - d) for d = (direction + 1)/2, direction ~ U(-1, 1), rotated by U(0, 360)
/// degrees and normalised to sum 1, applied with reflected borders. Returns a new image.
cv::Mat motionBlur(const cv::Mat& image, SampleRng& rng);

/// The hand crop the grasp label and the GUN-71 classifier see (§5.1 step 4 and 12, §5.5):
/// `hand.scale(1.2).expand_to_square()` cut from `frameRgb` with Pillow's crop (zero padded),
/// mirrored when it is the left hand, resized to 128x128 with Pillow's bilinear filter. `hand`
/// in pixels. Empty when the rounded crop is empty.
cv::Mat acpHandCrop(const cv::Mat& frameRgb, const core::Box& hand, bool left);

/// Draws one sample from `frameRgb` (CV_8UC3, RGB; 456x256 in the reference) and its record
/// (normalised boxes), following §5.1 steps 1-9, 11 and 12 (the colour jitter of step 10 is
/// applied when batches are built). Returns nullopt when nothing can be sampled (no hand and,
/// for an object draw, no object) so that the caller draws another item. Throws
/// core::InvalidArgument when the frame is not CV_8UC3. Thread-safe for distinct `rng`s.
std::optional<AcpSample> sampleAcpPatch(const cv::Mat& frameRgb, const core::AcpFrame& record,
                                        const AcpSamplingOptions& options, SampleRng& rng);

} // namespace hp::ml
