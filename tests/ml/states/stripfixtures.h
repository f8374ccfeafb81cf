// SPDX-License-Identifier: GPL-3.0-or-later
// Synthetic track strips in the miners' layout (crop k at x in [s·k, s·k + s)), for the
// dataset, loader and trainer tests.
#pragma once

#include "ml/states/strips.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace hp::test {

/// Writes `count` tracks of `length` crops of `side` px into `dir` and returns them. Track t
/// shows a disc whose colour depends on t and whose size changes along the track (a "state"
/// that evolves); hands are on every `handEvery`-th sample (none when 0).
inline std::vector<hp::ml::TrackStrip> makeStrips(const std::filesystem::path& dir, int count,
                                                  int length, int side = 32, int handEvery = 2,
                                                  const std::string& participant = "P01")
{
    std::vector<hp::ml::TrackStrip> strips;
    for (int t = 0; t < count; ++t) {
        hp::ml::TrackStrip s;
        s.video = participant + "_0" + std::to_string(1 + t % 3);
        s.participant = participant;
        s.name = s.video + "_01_" + std::to_string(t) + "_0";
        s.length = length;
        std::vector<cv::Mat> objects, hands;
        for (int k = 0; k < length; ++k) {
            cv::Mat crop(side, side, CV_8UC3, cv::Scalar(40, 40 + 5 * (t % 20), 90));
            const cv::Scalar colour((37 * t) % 255, (91 * t + 50) % 255, (53 * t + 120) % 255);
            cv::circle(crop, {side / 2, side / 2}, 3 + (k * (side / 3)) / length, colour, -1);
            objects.push_back(crop);
            cv::Mat hand(side, side, CV_8UC3, cv::Scalar(0, 0, 0));
            const bool hasHand = handEvery > 0 && k % handEvery == 0;
            if (hasHand)
                cv::rectangle(hand, {2, 2}, {side - 3, side / 2}, cv::Scalar(200, 150, 120), -1);
            hands.push_back(hand);
            const double x = 0.3 + 0.01 * k;
            s.objects.push_back({x, 0.4, x + 0.2, 0.6});
            if (hasHand) {
                s.hands.push_back(hp::core::Box{x - 0.1, 0.5, x + 0.05, 0.7});
                s.handValid.push_back(k);
            } else {
                s.hands.push_back(std::nullopt);
            }
        }
        s.objectStrip = dir / (s.name + ".jpg");
        hp::ml::writeStrip(s.objectStrip, objects);
        if (handEvery > 0) {
            s.handStrip = dir / (s.name + "_hand.jpg");
            hp::ml::writeStrip(s.handStrip, hands);
        }
        strips.push_back(std::move(s));
    }
    return strips;
}

} // namespace hp::test
