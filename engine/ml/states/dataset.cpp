// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/dataset.h"

#include "core/base/error.h"
#include "core/tracks/handmotion.h"
#include "ml/states/augment.h"
#include "ml/states/samplers.h"

#include <algorithm>

namespace hp::ml {
namespace {

constexpr int kMinHandFrames = 4; // hand_objects_full.yaml minlen_hands
constexpr int kSimClrTcnMinLength = 8;
constexpr int kTscMaxLength = 100;                      // configs/tsc.yaml maxlen
constexpr int kTcnMaxLength = 32;                       // configs/tcn.yaml maxlen
constexpr std::uint64_t kOrderStream = 0x6f72646572ull; // "order"

bool keeps(StatesMethod method, const TrackStrip& s)
{
    if (method == StatesMethod::TscOhc)
        return int(s.handValid.size()) >= kMinHandFrames && !s.handStrip.empty();
    if (method == StatesMethod::SimClrTcn)
        return s.length >= kSimClrTcnMinLength;
    return true;
}

} // namespace

BatchLayout batchLayout(StatesMethod method) noexcept
{
    switch (method) {
    case StatesMethod::TscOhc:
        return {4, 1, core::kHandMotionEncodingSize};
    case StatesMethod::Tcn:
        return {3, 1, 0};
    case StatesMethod::SimClrTcn:
        return {2, 2, 0};
    default:
        return {2, 1, 0};
    }
}

Batch::Batch(BatchLayout l, int n, int size)
    : layout(l)
    , items(n)
    , rows(n * l.rowsPerItem)
    , imageSize(size)
    , images(std::size_t(l.groups) * rows * 3 * size * size)
    , pose(std::size_t(rows) * l.poseWidth)
{
}

StatesDataset::StatesDataset(StatesMethod method, std::vector<TrackStrip> strips, int imageSize,
                             std::shared_ptr<StripCache> cache)
    : m_method(method)
    , m_imageSize(imageSize)
    , m_cache(std::move(cache))
{
    validateStrips(strips);
    for (auto& s : strips)
        if (keeps(method, s))
            m_strips.push_back(std::move(s));
    std::sort(m_strips.begin(), m_strips.end(),
              [](const TrackStrip& a, const TrackStrip& b) { return a.name < b.name; });
    if (method == StatesMethod::SimClr) {
        for (const auto& s : m_strips) {
            m_cropStart.push_back(m_items);
            m_items += s.length;
        }
    } else {
        m_items = std::int64_t(m_strips.size());
    }
}

std::vector<std::int64_t> StatesDataset::epochOrder(std::uint64_t seed, int epoch) const
{
    SampleRng rng(seed ^ kOrderStream, std::uint64_t(epoch), ~std::uint64_t(0));
    if (m_method != StatesMethod::Tcn)
        return shuffledOrder(m_items, rng);
    std::vector<double> weights;
    for (const auto& s : m_strips)
        weights.push_back(s.length);
    return weightedSample(weights, m_items, rng);
}

void StatesDataset::build(std::int64_t item, SampleRng& rng, Batch& batch, int slot) const
{
    // Frame indices are drawn first, so that each strip is decoded once, across the crops the
    // item needs only (StripCache::crops); the view parameters follow.
    const int size = m_imageSize;
    auto simclrView = [&](const cv::Mat& crop, int group, int row) {
        simClrTransform(crop, drawSimClrParams(crop.cols, crop.rows, rng), size,
                        batch.image(group, row));
    };
    if (m_method == StatesMethod::SimClr) {
        // The strip holding crop `item`, and the crop's position in it.
        const auto it = std::upper_bound(m_cropStart.begin(), m_cropStart.end(), item) - 1;
        const TrackStrip& s = m_strips[std::size_t(it - m_cropStart.begin())];
        const cv::Mat crop = m_cache->crops(s.objectStrip, s.length, {int(item - *it)})[0];
        for (int view = 0; view < 2; ++view)
            simclrView(crop, view, slot);
        return;
    }
    const TrackStrip& s = m_strips[std::size_t(item)];
    switch (m_method) {
    case StatesMethod::Tsc: {
        const FramePair p = drawTscPair(s.length, rng, kTscMaxLength);
        const auto crops = m_cache->crops(s.objectStrip, s.length, {p.first, p.second});
        simclrView(crops[0], 0, slot);
        simclrView(crops[1], 1, slot);
        return;
    }
    case StatesMethod::TscOhc: {
        const FramePair p = drawTscPair(s.length, rng, kTscMaxLength);
        const FramePair oh = drawOhcPair(s.handValid, s.length, rng);
        const auto objects = m_cache->crops(s.objectStrip, s.length, {p.first, p.second, oh.first});
        const cv::Mat hand = m_cache->crops(s.handStrip, s.length, {oh.second})[0];
        simclrView(objects[0], 0, slot);
        simclrView(objects[1], 1, slot);
        const cv::Mat& object = objects[2];
        // One shared parameter set without flip; only the blur sigma is drawn per crop.
        SimClrParams shared = drawSimClrParams(object.cols, object.rows, rng, false);
        simClrTransform(object, shared, size, batch.image(2, slot));
        shared.sigma = rng.uniform(0.1, 2.0);
        simClrTransform(hand, shared, size, batch.image(3, slot));
        float* pose = batch.pose.data() + std::size_t(slot) * core::kHandMotionEncodingSize;
        const auto motion = core::handPose(s.objects, s.hands, s.handValid, oh.first, oh.second);
        if (motion) {
            const auto code = core::encodeHandMotion((*motion)[0]); // the full model: m(ohh)
            std::copy(code.begin(), code.end(), pose);
        } else {
            std::fill(pose, pose + core::kHandMotionEncodingSize, 0.0f); // degenerate box
        }
        return;
    }
    case StatesMethod::Tcn: {
        const FrameTriplet t = drawTcnTriplet(s.length, rng, kTcnMaxLength);
        const auto crops =
            m_cache->crops(s.objectStrip, s.length, {t.anchor, t.positive, t.negative});
        for (int g = 0; g < 3; ++g) {
            const cv::Mat& crop = crops[std::size_t(g)];
            tcnTransform(crop, drawTcnParams(crop.cols, crop.rows, rng), size,
                         batch.image(g, slot));
        }
        return;
    }
    case StatesMethod::SimClrTcn: {
        const FramePair p = drawSimClrTcnPair(s.length, rng);
        const auto crops = m_cache->crops(s.objectStrip, s.length, {p.first, p.second});
        for (int view = 0; view < 2; ++view) {
            simclrView(crops[0], view, slot);
            simclrView(crops[1], view, slot + batch.items);
        }
        return;
    }
    case StatesMethod::SimClr:
        break;
    }
}

} // namespace hp::ml
