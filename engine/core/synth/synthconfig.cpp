// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/synthconfig.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <cmath>
#include <cstdio>

namespace hp::core {

namespace {

constexpr FrameRate kFps50{50, 1};
constexpr FrameRate kFpsNtsc{60000, 1001};

} // namespace

std::string FrameRate::label() const
{
    if (denominator == 1)
        return str(numerator);
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", value());
    return text;
}

std::string FrameRate::csvText() const
{
    if (denominator == 1)
        return str(numerator, ".0");
    // Python's str() of the float the EPIC file was written from has 15 significant digits.
    char text[32];
    std::snprintf(text, sizeof text, "%.15g", value());
    return text;
}

int SynthConfig::framesPerVideo() const noexcept
{
    return int(std::lround(seconds * fps.value()));
}

void SynthConfig::validate() const
{
    if (participants < 1 || participants > 99)
        throw InvalidArgument("--participants", str("must be 1..99, not ", participants));
    if (videosPerParticipant < 1 || videosPerParticipant > 99)
        throw InvalidArgument("--videos-per-participant",
                              str("must be 1..99, not ", videosPerParticipant));
    if (!std::isfinite(seconds) || seconds < 1 || seconds > 600)
        throw InvalidArgument("--seconds", str("must be 1..600, not ", seconds));
    if (!(fps == kFps50) && !(fps == kFpsNtsc))
        throw InvalidArgument("--fps", str("must be 50 or 59.94, not ", fps.label()));
    if (!((width == 456 && height == 256) || (width == 1920 && height == 1080)))
        throw InvalidArgument("--size",
                              str("must be 456x256 or 1920x1080, not ", width, "x", height));
    if (!((roiWidth == 0 && roiHeight == 0) || (roiWidth == 456 && roiHeight == 256) ||
          (roiWidth == 1920 && roiHeight == 1080)))
        throw InvalidArgument("--roi-size",
                              str("must be 456x256 or 1920x1080, not ", roiWidth, "x", roiHeight));
}

FrameRate parseFrameRate(std::string_view text)
{
    const std::string_view t = trim(text);
    if (t == "50" || t == "50.0")
        return kFps50;
    if (t == "59.94" || t == "60000/1001")
        return kFpsNtsc;
    throw InvalidArgument("--fps", str("must be 50 or 59.94, not '", printable(t, 20), "'"));
}

RoiExtent parseRoiExtent(std::string_view text)
{
    const std::string_view t = trim(text);
    for (const RoiExtent e : {RoiExtent::Parts, RoiExtent::Objects})
        if (t == roiExtentName(e))
            return e;
    throw InvalidArgument("--roi-regions",
                          str("must be parts or objects, not '", printable(t, 20), "'"));
}

void parseVideoSize(std::string_view text, int& width, int& height, const std::string& option)
{
    const std::string_view t = trim(text);
    if (t == "456x256") {
        width = 456;
        height = 256;
        return;
    }
    if (t == "1920x1080") {
        width = 1920;
        height = 1080;
        return;
    }
    throw InvalidArgument(option,
                          str("must be 456x256 or 1920x1080, not '", printable(t, 20), "'"));
}

std::string participantId(int participant)
{
    char text[16];
    std::snprintf(text, sizeof text, "P%02d", participant + 1);
    return text;
}

std::string videoId(int participant, int video)
{
    char text[16];
    std::snprintf(text, sizeof text, "_%02d", video + 1);
    return participantId(participant) + text;
}

} // namespace hp::core
