// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/handmask.h"

#include "core/roi/roiraster.h"
#include "core/roi/roiregion.h"
#include "core/tracks/trackhands.h"
#include "db/detectionrepository.h"
#include "db/roirepository.h"
#include "db/videorepository.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <optional>
#include <string>

namespace hp::db {

namespace {

/// The EPIC-ROI hand layer of an annotated frame, scaled to `size`.
cv::Mat annotatedHands(RoiRepository& roi, const RoiFrameRecord& frame, cv::Size size)
{
    const cv::Mat gt = core::gtLayer(roi.composedRaster(frame), {"1234", 0});
    cv::Mat mask(gt.size(), CV_8UC1, cv::Scalar(0));
    mask.setTo(core::kGtHand, gt == core::kGtHand);
    if (mask.size() != size)
        cv::resize(mask, mask, size, 0, 0, cv::INTER_NEAREST);
    return mask;
}

/// The filled boxes of the confident hand detections, in pixels of `size`.
cv::Mat detectedHands(const core::FrameDetections& detections, cv::Size size)
{
    cv::Mat mask(size, CV_8UC1, cv::Scalar(0));
    const double threshold = core::TrackHandOptions{}.handThreshold;
    for (const core::HandDetection& hand : detections.hands) {
        if (!(hand.score > threshold) || !hand.box.isValid())
            continue;
        const core::Box b = hand.box.clamped(0, 1).scaled(size.width, size.height);
        const cv::Point topLeft(int(std::floor(b.left)), int(std::floor(b.top)));
        const cv::Point bottomRight(int(std::ceil(b.right)) - 1, int(std::ceil(b.bottom)) - 1);
        if (bottomRight.x >= topLeft.x && bottomRight.y >= topLeft.y)
            cv::rectangle(mask, topLeft, bottomRight, cv::Scalar(core::kGtHand), cv::FILLED);
    }
    return mask;
}

} // namespace

cv::Mat storedHandMask(Connection& connection, std::string_view videoCode, std::int64_t frameIndex,
                       cv::Size size)
{
    if (videoCode.empty() || frameIndex < 0 || size.width <= 0 || size.height <= 0)
        return {};
    cv::Mat mask;
    RoiRepository roi(connection);
    if (const std::optional<RoiFrameRecord> frame =
            roi.frameByName(core::roiFrameName(videoCode, frameIndex))) {
        mask = annotatedHands(roi, *frame, size);
    } else {
        const std::optional<VideoRecord> video = VideoRepository(connection).findByCode(videoCode);
        if (!video)
            return {};
        const std::optional<core::FrameDetections> detections =
            DetectionRepository(connection).frame(video->id, frameIndex);
        if (!detections)
            return {};
        mask = detectedHands(*detections, size);
    }
    return cv::countNonZero(mask) ? mask : cv::Mat();
}

} // namespace hp::db
