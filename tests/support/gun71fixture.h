// SPDX-License-Identifier: GPL-3.0-or-later
// A tiny GUN-71 set in the class-folder layout for tests that train the grasp classifier:
// three classes of coloured synthetic "hands", four crops each from subjects S1 and S2.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace hp::test {

/// Writes DIR/G01, G11, G28 with crops named G01S1Obj1Fr0.jpg ...; false when a write fails.
inline bool writeSyntheticGun71(const std::filesystem::path& dir)
{
    const std::vector<std::pair<std::string, cv::Scalar>> classes{
        {"G01", {200, 30, 30}}, {"G11", {30, 200, 30}}, {"G28", {30, 30, 200}}};
    for (const auto& [label, colour] : classes) {
        std::filesystem::create_directories(dir / label);
        for (int i = 0; i < 4; ++i) {
            cv::Mat img(96, 96, CV_8UC3, colour);
            cv::circle(img, {48, 48}, 10 + 5 * i, cv::Scalar::all(255), -1);
            const std::string name =
                label + "S" + std::to_string(1 + i % 2) + "Obj1Fr" + std::to_string(i) + ".jpg";
            if (!cv::imwrite((dir / label / name).string(), img))
                return false;
        }
    }
    return true;
}

} // namespace hp::test
