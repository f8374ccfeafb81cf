// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/acpsampler.h"

#include "core/base/error.h"
#include "core/imaging/pillowresample.h"
#include "ml/states/samplerng.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace hp::ml {
namespace {

core::Box flipBox(const core::Box& b, int width) noexcept
{
    return {width - b.right, b.top, width - b.left, b.bottom};
}

/// `set_valdims`: the rows and columns holding any non-zero red value, as
/// [first col, first row, last col, last row]; nullopt for an all-black frame.
std::optional<core::Box> validRegion(const cv::Mat& rgb)
{
    int minX = rgb.cols, maxX = -1, minY = rgb.rows, maxY = -1;
    for (int y = 0; y < rgb.rows; ++y) {
        const std::uint8_t* row = rgb.ptr<std::uint8_t>(y);
        for (int x = 0; x < rgb.cols; ++x) {
            if (row[3 * x] == 0)
                continue;
            minX = std::min(minX, x);
            maxX = std::max(maxX, x);
            minY = std::min(minY, y);
            maxY = std::max(maxY, y);
        }
    }
    if (maxX < 0)
        return std::nullopt;
    return core::Box{double(minX), double(minY), double(maxX), double(maxY)};
}

/// Pillow crop + resize, or an empty Mat when the rounded crop is empty.
cv::Mat cropResize(const cv::Mat& image, const core::Box& box, int size, core::PillowFilter filter)
{
    const cv::Mat crop = core::pillowCrop(image, box.left, box.top, box.right, box.bottom);
    if (crop.empty() || crop.cols < 1 || crop.rows < 1)
        return {};
    return core::pillowResize(crop, {size, size}, filter);
}

/// The objects large enough to centre a patch in (§5.1 step 7, ch = 2).
std::vector<core::Box> patchObjects(const AcpFrameBoxes& boxes, const AcpSamplingOptions& options)
{
    std::vector<core::Box> out;
    for (const core::Box& o : boxes.objects)
        if (o.width() > options.minObjectPatch && o.height() > options.minObjectPatch)
            out.push_back(o);
    return out;
}

core::Box objectPatch(const core::Box& object, SampleRng& rng)
{
    return sampleSquareInside(scaleBox(object, 1.2), object.width() * 0.5, object.height() * 0.5,
                              object.width() * 0.75, object.height() * 0.75, rng);
}

} // namespace

std::string_view patchKindName(PatchKind kind) noexcept
{
    switch (kind) {
    case PatchKind::HandPositive:
        return "hand";
    case PatchKind::HandNegative:
        return "negative";
    case PatchKind::Object:
        return "object";
    case PatchKind::Random:
        return "random";
    }
    return "?";
}

AcpFrameBoxes acpFrameBoxes(const core::AcpFrame& frame, int width, int height,
                            const AcpSamplingOptions& options)
{
    AcpFrameBoxes out;
    if (frame.leftHand)
        out.leftHand = frame.leftHand->scaled(width, height);
    if (frame.rightHand)
        out.rightHand = frame.rightHand->scaled(width, height);
    for (std::size_t i = 0; i < frame.objects.size(); ++i) {
        const float score = i < frame.objectScores.size() ? frame.objectScores[i] : 0.0f;
        if (!(score > options.objectScore))
            continue;
        const core::Box b = frame.objects[i].scaled(width, height);
        if (b.width() < options.maxObjectSide && b.height() < options.maxObjectSide)
            out.objects.push_back(b);
    }
    return out;
}

cv::Mat acpTargetMask(const AcpFrameBoxes& boxes, int width, int height, bool withHands,
                      bool withObjects)
{
    cv::Mat mask(height, width, CV_8UC1, cv::Scalar(0));
    const auto fill = [&](const core::Box& b) {
        if (!b.isValid())
            return;
        const int l = std::clamp(int(b.left), 0, width), r = std::clamp(int(b.right), 0, width);
        const int t = std::clamp(int(b.top), 0, height), d = std::clamp(int(b.bottom), 0, height);
        if (r > l && d > t)
            mask(cv::Rect(l, t, r - l, d - t)).setTo(255);
    };
    if (withObjects)
        for (const core::Box& o : boxes.objects)
            fill(o);
    if (withHands) {
        if (boxes.leftHand)
            fill(*boxes.leftHand);
        if (boxes.rightHand)
            fill(*boxes.rightHand);
    }
    return mask;
}

cv::Mat acpContextInput(const cv::Mat& image, const core::Box& square, ContextLayout layout,
                        bool hide)
{
    cv::Mat input =
        cropResize(image, contextBox(square, layout), kAcpInputSize, core::PillowFilter::Lanczos);
    if (hide && !input.empty()) {
        const MaskBlock block = maskBlock(layout);
        input(cv::Rect(block.left, block.top, block.size, block.size)).setTo(cv::Scalar::all(0));
    }
    return input;
}

cv::Mat motionBlur(const cv::Mat& image, SampleRng& rng)
{
    const int k = 3 + int(rng.index(8));
    const double angle = rng.uniform(0, 360);
    const double direction = (rng.uniform(-1, 1) + 1) / 2;
    cv::Mat line(k, k, CV_32F, cv::Scalar(0));
    for (int i = 0; i < k; ++i)
        line.at<float>(i, k / 2) = float(direction + (1 - 2 * direction) * i / double(k - 1));
    const cv::Point2f centre((k - 1) / 2.0f, (k - 1) / 2.0f);
    cv::Mat kernel;
    cv::warpAffine(line, kernel, cv::getRotationMatrix2D(centre, angle, 1.0), line.size(),
                   cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
    const double sum = cv::sum(kernel)[0];
    if (sum <= 1e-6)
        return image.clone();
    kernel /= sum;
    cv::Mat out;
    cv::filter2D(image, out, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT_101);
    return out;
}

cv::Mat acpHandCrop(const cv::Mat& frameRgb, const core::Box& hand, bool left)
{
    const core::Box box = expandToSquare(scaleBox(hand, 1.2), frameRgb.cols, frameRgb.rows);
    cv::Mat crop = core::pillowCrop(frameRgb, box.left, box.top, box.right, box.bottom);
    if (crop.cols < 1 || crop.rows < 1)
        return {};
    if (left)
        cv::flip(crop, crop, 1);
    return core::pillowResize(crop, {kAcpInputSize, kAcpInputSize}, core::PillowFilter::Bilinear);
}

std::optional<AcpSample> sampleAcpPatch(const cv::Mat& frameRgb, const core::AcpFrame& record,
                                        const AcpSamplingOptions& options, SampleRng& rng)
{
    if (frameRgb.type() != CV_8UC3 || frameRgb.empty())
        throw core::InvalidArgument("frame", "expected a non-empty 8-bit RGB image");
    const int width = frameRgb.cols;
    const int height = frameRgb.rows;
    AcpSample sample;

    // Steps 1-4: blur, boxes in pixels, the hand crop boxes on the original frame.
    sample.blurred = options.motionBlur && rng.chance(0.5);
    cv::Mat image = sample.blurred ? motionBlur(frameRgb, rng) : frameRgb;
    AcpFrameBoxes boxes = acpFrameBoxes(record, width, height, options);
    const AcpFrameBoxes original = boxes;
    if (!options.useHands)
        boxes.leftHand = boxes.rightHand = std::nullopt;

    // Step 5: flip the frame and every box (labels stay with their hands).
    sample.flipped = options.flip && rng.chance(0.5);
    if (sample.flipped) {
        cv::Mat flipped;
        cv::flip(image, flipped, 1);
        image = flipped;
        for (auto* hand : {&boxes.leftHand, &boxes.rightHand})
            if (*hand)
                **hand = flipBox(**hand, width);
        for (core::Box& o : boxes.objects)
            o = flipBox(o, width);
    }

    // Step 6: the target mask.
    const cv::Mat mask = acpTargetMask(boxes, width, height, options.useHands, options.useObjects);

    // Step 7: the square.
    const std::vector<core::Box> objects =
        options.useObjects ? patchObjects(boxes, options) : std::vector<core::Box>{};
    if (options.useHands) {
        const std::int64_t ch = rng.index(3);
        if (ch == 2 && !objects.empty()) {
            sample.kind = PatchKind::Object;
            sample.square =
                objectPatch(objects[std::size_t(rng.index(std::int64_t(objects.size())))], rng);
        } else {
            const bool preferRight = ch == 1;
            if (!boxes.leftHand && !boxes.rightHand)
                return std::nullopt;
            const bool right = preferRight ? bool(boxes.rightHand) : !boxes.leftHand;
            sample.side = right ? core::HandSide::Right : core::HandSide::Left;
            const core::Box& hand = right ? *boxes.rightHand : *boxes.leftHand;
            const core::Box sq =
                scaleBox(scaleBox(expandToSquare(hand, width, height), 1.1), rng.uniform(1.0, 1.3));
            if (rng.chance(0.5)) {
                sample.kind = PatchKind::HandPositive;
                sample.square = sq;
            } else {
                const std::optional<core::Box> valid = validRegion(image);
                if (!valid)
                    return std::nullopt;
                sample.kind = PatchKind::HandNegative;
                sample.square = sampleSquareInside(*valid, hand.width(), hand.height(),
                                                   hand.width() * 1.3, hand.height() * 1.3, rng);
            }
        }
    } else {
        if (objects.empty())
            return std::nullopt;
        const core::Box& object = objects[std::size_t(rng.index(std::int64_t(objects.size())))];
        if (rng.chance(0.5)) {
            sample.kind = PatchKind::Object;
            sample.square = objectPatch(object, rng);
        } else {
            const std::optional<core::Box> valid = validRegion(image);
            if (!valid)
                return std::nullopt;
            sample.kind = PatchKind::Random;
            sample.square = sampleSquareInside(*valid, object.width() * 0.5, object.height() * 0.5,
                                               object.width() * 0.75, object.height() * 0.75, rng);
        }
    }

    // Steps 8, 9 and 11: context input and target.
    sample.context = contextBox(sample.square, options.context);
    sample.input = acpContextInput(image, sample.square, options.context, options.hideHand);
    const cv::Mat target =
        cropResize(mask, sample.square, kAcpOutputSize, core::PillowFilter::Nearest);
    if (sample.input.empty() || target.empty())
        return std::nullopt;
    cv::threshold(target, sample.target, 127, 1, cv::THRESH_BINARY);

    // Step 12: the grasp input, from the original frame.
    if (sample.kind == PatchKind::HandPositive) {
        const bool left = sample.side == core::HandSide::Left;
        sample.hand = acpHandCrop(frameRgb, left ? *original.leftHand : *original.rightHand, left);
        sample.handSampled = !sample.hand.empty();
    }
    return sample;
}

} // namespace hp::ml
