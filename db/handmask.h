// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string_view>

namespace hp::db {

class Connection;

/// The hands of frame `frameIndex` (0-based, the player's and the detections' index) of video
/// `videoCode` as the project knows them, for §5.7's hand filter of ACP inference: where the
/// frame has an EPIC-ROI annotation, its hand/arm layer (the annotator's outline beats a box);
/// otherwise the boxes of the stored hand detections scoring above
/// core::TrackHandOptions::handThreshold, filled. A CV_8UC1 mask of `size` with
/// core::kGtHand (128) on the hands and 0 elsewhere, or an empty Mat when the frame has no
/// hand (so a frame without hands keys a heatmap cache like an unmasked one). Reads only;
/// throws db::Error, or core::Error for stored detections that do not decode.
cv::Mat storedHandMask(Connection& connection, std::string_view videoCode, std::int64_t frameIndex,
                       cv::Size size);

} // namespace hp::db
