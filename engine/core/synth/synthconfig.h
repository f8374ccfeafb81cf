// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/synth/shape.h"

#include <cstdint>
#include <string>
#include <string_view>

namespace hp::core {

/// A video frame rate as an exact fraction: 50/1 or 60000/1001 (59.94, the NTSC rate most
/// EPIC-KITCHENS videos have; the track sampler of reference 2.1 treats it differently from 50).
struct FrameRate {
    int numerator = 50;
    int denominator = 1;

    double value() const noexcept { return double(numerator) / denominator; }
    /// "50" or "59.94".
    std::string label() const;
    /// As EPIC_100_video_info.csv writes it: "50.0", "59.9400599400599".
    std::string csvText() const;

    friend bool operator==(const FrameRate&, const FrameRate&) = default;
};

/// What `handprobe synth` generates. Sizes are pixels of the written videos; the world itself
/// is resolution-independent, so detections and ground truth do not depend on the size.
struct SynthConfig {
    int participants = 2;         ///< kitchens P01..; 1..99
    int videosPerParticipant = 2; ///< videos Pxx_01..; 1..99
    double seconds = 20;          ///< per video; 1..600
    FrameRate fps;
    int width = 456; ///< 456x256 (the EPIC rgb_frames size) or 1920x1080 (full resolution)
    int height = 256;
    std::uint64_t seed = 0;
    /// Detector realism on contacted objects (`--contact-detector`): while a hand touches an
    /// object its score level is U(0.85, 0.98), as a hand-object contact detector scores the
    /// object in contact. Off by default: the worlds of every other use stay byte-identical.
    bool contactDetector = false;
    /// The size of the ROI-annotated frames (`--roi-size`). 0x0 (default): the video's size,
    /// masks only. Otherwise each annotated frame is also written as a still, roi/<name>.jpg,
    /// with its masks at that size, as EPIC-ROI's frames are stills of the full-resolution
    /// videos (1920x1080, the size ACP's 30/50/80 px inference squares are set for) while
    /// training reads 456x256 frames.
    int roiWidth = 0;
    int roiHeight = 0;

    /// How much of each object the ROI masks mark (`--roi-regions`). Parts (default): the
    /// graspable parts alone. Objects: the whole of every portable object as well, as
    /// EPIC-ROI's object categories do (about four fifths of its positive pixels); only the
    /// masks and the region lists change, the videos and detections do not.
    RoiExtent roiExtent = RoiExtent::Parts;

    bool roiStills() const noexcept { return roiWidth > 0; }

    /// Frames per video: seconds x fps, rounded.
    int framesPerVideo() const noexcept;
    int videoCount() const noexcept { return participants * videosPerParticipant; }
    /// Throws InvalidArgument naming the option ("--fps", "--size", ...) when a value is out of
    /// range.
    void validate() const;
};

/// Parses "50" or "59.94" (also "60000/1001"). Throws InvalidArgument("--fps", ...) otherwise.
FrameRate parseFrameRate(std::string_view text);
/// Parses "456x256" or "1920x1080". Throws InvalidArgument(option, ...) otherwise.
void parseVideoSize(std::string_view text, int& width, int& height,
                    const std::string& option = "--size");

/// Parses "parts" or "objects". Throws InvalidArgument("--roi-regions", ...) otherwise.
RoiExtent parseRoiExtent(std::string_view text);

/// EPIC-style ids: participantId(0) == "P01", videoId(0, 1) == "P01_02".
std::string participantId(int participant);
std::string videoId(int participant, int video);

} // namespace hp::core
