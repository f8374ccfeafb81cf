// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/box.h"

#include <array>
#include <optional>
#include <span>
#include <vector>

namespace hp::core {

/// The hand box relative to the object box (reference §2.4), in normalised coordinates:
/// `m(p) = [(cx_o - cx_p) / W_o, (cy_o - cy_p) / H_o, W_p / W_o, H_p / H_o]`.
using HandMotion = std::array<double, 4>;

/// Values of the NeRF-style positional encoding of one HandMotion.
inline constexpr int kHandMotionEncodingSize = 100;
inline constexpr int kHandMotionFrequencies = 12;

/// m(hand) relative to `object` (raw, unsmoothed boxes). nullopt when the object box has zero
/// width or height (the reference would divide by zero).
std::optional<HandMotion> handMotion(const Box& object, const Box& hand) noexcept;

/// The hand entries that may pair with object entry `oho` (reference §2.4):
/// `{v in valid : |v - oho| <= stripLength / 4}` (integer division, L the full strip length),
/// in the order of `valid` (the ascending `hand_valid_indices`).
std::vector<int> handCandidates(std::span<const int> valid, int oho, int stripLength);

/// `hand_pose = [m(ohh), m(h2), m(h3)]` (reference §2.4): h2 and h3 are the neighbours of
/// `ohh` in `valid` (h2 = V[max(0, pos-1)], h3 = V[min(pos+1, |V|-1)], repeating ohh at the
/// ends); every box is taken relative to the raw object box of entry `oho`.
/// `objects[k]` and `hands[k]` are the raw boxes of sample k (hands[k] set for k in valid).
/// nullopt when ohh is not in `valid`, a hand is missing or handMotion fails.
std::optional<std::array<HandMotion, 3>> handPose(std::span<const Box> objects,
                                                  std::span<const std::optional<Box>> hands,
                                                  std::span<const int> valid, int oho, int ohh);

/// `PosEncodingNeRF` with 12 frequencies on one 4-vector c, as float32 like the reference
/// tensor: c0..c3, then for i = 0..11 and j = 0..3 (j inner) sin(2^i pi c_j), cos(2^i pi c_j),
/// 4 + 2*4*12 = 100 values in that order.
std::array<float, kHandMotionEncodingSize> encodeHandMotion(const HandMotion& c) noexcept;

} // namespace hp::core
