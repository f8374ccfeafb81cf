// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/handmotion.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hp::core {

std::optional<HandMotion> handMotion(const Box& object, const Box& hand) noexcept
{
    const double w = object.width();
    const double h = object.height();
    if (!(w != 0) || !(h != 0))
        return std::nullopt;
    const Vec2 co = object.center();
    const Vec2 cp = hand.center();
    return HandMotion{(co.x - cp.x) / w, (co.y - cp.y) / h, hand.width() / w, hand.height() / h};
}

std::vector<int> handCandidates(std::span<const int> valid, int oho, int stripLength)
{
    const int reach = stripLength / 4;
    std::vector<int> out;
    for (const int v : valid)
        if (std::abs(v - oho) <= reach)
            out.push_back(v);
    return out;
}

std::optional<std::array<HandMotion, 3>> handPose(std::span<const Box> objects,
                                                  std::span<const std::optional<Box>> hands,
                                                  std::span<const int> valid, int oho, int ohh)
{
    const auto it = std::find(valid.begin(), valid.end(), ohh);
    if (it == valid.end() || oho < 0 || std::size_t(oho) >= objects.size())
        return std::nullopt;
    const std::ptrdiff_t pos = it - valid.begin();
    const std::ptrdiff_t last = std::ptrdiff_t(valid.size()) - 1;
    const int picks[3] = {ohh, valid[std::size_t(std::max<std::ptrdiff_t>(0, pos - 1))],
                          valid[std::size_t(std::min(pos + 1, last))]};
    std::array<HandMotion, 3> pose{};
    for (int k = 0; k < 3; ++k) {
        const int v = picks[k];
        if (v < 0 || std::size_t(v) >= hands.size() || !hands[std::size_t(v)])
            return std::nullopt;
        const std::optional<HandMotion> m =
            handMotion(objects[std::size_t(oho)], *hands[std::size_t(v)]);
        if (!m)
            return std::nullopt;
        pose[std::size_t(k)] = *m;
    }
    return pose;
}

std::array<float, kHandMotionEncodingSize> encodeHandMotion(const HandMotion& c) noexcept
{
    std::array<float, kHandMotionEncodingSize> out{};
    std::size_t at = 0;
    for (const double v : c)
        out[at++] = float(v);
    for (int i = 0; i < kHandMotionFrequencies; ++i) {
        // torch multiplies a float32 tensor by the Python double (2**i)*pi, cast to float32.
        const float freq = float(double(1 << i) * std::numbers::pi);
        for (int j = 0; j < 4; ++j) {
            const float x = freq * float(c[std::size_t(j)]);
            out[at++] = std::sin(x);
            out[at++] = std::cos(x);
        }
    }
    return out;
}

} // namespace hp::core
