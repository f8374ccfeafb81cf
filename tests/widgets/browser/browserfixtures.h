// SPDX-License-Identifier: GPL-3.0-or-later
// Synthetic videos and annotations shared by the browser tests.
#pragma once

#include "core/video/testpattern.h"
#include "core/video/videowriter.h"
#include "widgets/video/videoannotations.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <QImage>

#include <filesystem>
#include <memory>

namespace hp::test {

/// A TestPattern video (each frame shows its number as blocks) of `frames` frames.
inline std::filesystem::path writePatternVideo(const std::filesystem::path& file, int frames,
                                               int width = 256, int height = 144, int fps = 30,
                                               int gop = 12)
{
    core::VideoWriterOptions options;
    options.fpsNumerator = fps;
    options.gopSize = gop;
    options.preset = "ultrafast";
    core::VideoWriter writer(file, width, height, options);
    const core::TestPattern pattern(width, height);
    for (int i = 0; i < frames; ++i)
        writer.write(pattern.frame(i));
    writer.finish();
    return file;
}

/// A flat mid-grey video (lossless), so overlay pixels stand out against known values.
inline std::filesystem::path writeFlatVideo(const std::filesystem::path& file, int frames,
                                            int width = 320, int height = 180)
{
    core::VideoWriterOptions options;
    options.quality = 0;
    options.preset = "ultrafast";
    core::VideoWriter writer(file, width, height, options);
    const cv::Mat grey(height, width, CV_8UC3, cv::Scalar(128, 128, 128));
    for (int i = 0; i < frames; ++i)
        writer.write(grey);
    writer.finish();
    return file;
}

/// The frame number the TestPattern blocks of `image` (RGB32) show, -1 when unreadable.
inline std::int64_t patternNumber(const QImage& image)
{
    const QImage rgb32 = image.convertToFormat(QImage::Format_RGB32);
    const cv::Mat bgra(rgb32.height(), rgb32.width(), CV_8UC4, const_cast<uchar*>(rgb32.bits()),
                       std::size_t(rgb32.bytesPerLine()));
    cv::Mat bgr;
    cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
    return core::TestPattern(rgb32.width(), rgb32.height()).readNumber(bgr);
}

inline core::HandDetection hand(core::Box box, core::HandSide side, core::HandState state,
                                float score, core::Vec2 offset = {})
{
    core::HandDetection h;
    h.box = box;
    h.side = side;
    h.state = state;
    h.score = score;
    h.objectOffset = offset;
    return h;
}

/// `frames` frames where a left hand (box 0.1..0.3 x 0.4..0.8, portable contact, score 0.9)
/// holds one object (0.35..0.55 x 0.45..0.75, score 0.8) from frame 10 on, and a right hand
/// (0.7..0.9 x 0.3..0.6, no contact, score 0.3) appears in frames 0..19. The object is track
/// #3 over frames 10..frames-1.
inline std::shared_ptr<ui::VideoAnnotations> simpleAnnotations(int frames)
{
    auto a = std::make_shared<ui::VideoAnnotations>();
    ui::TrackSpan track;
    track.trackId = 77;
    track.trackIndex = 3;
    track.startFrame = 10;
    track.endFrame = frames - 1;
    for (int f = 0; f < frames; ++f) {
        core::FrameDetections d;
        if (f >= 10) {
            const core::Box object{0.35, 0.45, 0.55, 0.75};
            const core::Box handBox{0.1, 0.4, 0.3, 0.8};
            // Offset from the hand centre (0.2, 0.6) to the object centre (0.45, 0.6).
            d.hands.push_back(hand(handBox, core::HandSide::Left, core::HandState::PortableObject,
                                   0.9f, {0.25, 0.0}));
            d.objects.push_back({object, 0.8f});
            track.entries.push_back({f, 0});
        }
        if (f < 20)
            d.hands.push_back(hand({0.7, 0.3, 0.9, 0.6}, core::HandSide::Right,
                                   core::HandState::NoContact, 0.3f));
        a->detections.add(f, d);
    }
    a->tracks.push_back(track);
    a->narrations.push_back(
        {5, 25, QStringLiteral("take"), QStringLiteral("cup"), QStringLiteral("take cup")});
    a->marks.push_back({12, ui::FrameMark::Kind::StateLabel, QStringLiteral("cup: open")});
    a->finish();
    return a;
}

} // namespace hp::test
