// SPDX-License-Identifier: GPL-3.0-or-later
// The per-method training samples of reference.md §3.4-§3.8 built from track strips, and the
// batch layout the trainer turns into tensors. Torch-free: a Batch is plain float buffers.
#pragma once

#include "ml/states/statesconfig.h"
#include "ml/states/strips.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace hp::ml {

class SampleRng;

/// Image groups per item and what they are, per method:
///   tsc, simclr:  2 groups (view 1, view 2), 1 row per item;
///   tsc+ohc:      4 groups (o, o', o_oh, hand) and a 100-value pose per row;
///   tcn:          3 groups (anchor, positive, negative);
///   simclr+tcn:   2 groups (view 1, view 2) of 2 rows per item (frames x1 and x2), so a
///                 batch of B tracks is an NT-Xent batch of 2B (§3.8).
struct BatchLayout {
    int groups = 2;
    int rowsPerItem = 1;
    int poseWidth = 0;
};
BatchLayout batchLayout(StatesMethod method) noexcept;

/// One batch: `layout.groups` contiguous blocks of `rows` x 3 x size x size normalised images
/// (each block is a ready N x 3 x S x S tensor) and rows x poseWidth pose values.
struct Batch {
    BatchLayout layout;
    int items = 0;
    int rows = 0; ///< items * rowsPerItem
    int imageSize = 0;
    std::vector<float> images;
    std::vector<float> pose;

    Batch(BatchLayout layout, int items, int imageSize);
    std::size_t imageFloats() const noexcept { return std::size_t(3) * imageSize * imageSize; }
    float* image(int group, int row) noexcept
    {
        return images.data() + (std::size_t(group) * rows + std::size_t(row)) * imageFloats();
    }
    const float* group(int g) const noexcept
    {
        return images.data() + std::size_t(g) * rows * imageFloats();
    }
    std::int64_t imageCount() const noexcept { return std::int64_t(layout.groups) * rows; }
};

/// The samples of one method over one split. Strips are filtered by the method's rules
/// (tsc+ohc: at least 4 hand frames, `minlen_hands`; simclr+tcn: length >= 8) and sorted by
/// name like the reference's datasets. Items are strips, except for SimCLR, whose items are
/// every crop of every strip (§3.6). Thread-safe for concurrent build() calls.
class StatesDataset {
public:
    StatesDataset(StatesMethod method, std::vector<TrackStrip> strips, int imageSize,
                  std::shared_ptr<StripCache> cache);

    StatesMethod method() const noexcept { return m_method; }
    int imageSize() const noexcept { return m_imageSize; }
    std::int64_t size() const noexcept { return m_items; }
    const std::vector<TrackStrip>& strips() const noexcept { return m_strips; }

    /// The items of epoch `epoch` in order: a shuffled pass, or for TCN size() draws with
    /// replacement weighted by strip length (WeightedRandomSampler, §3.7). Deterministic in
    /// (seed, epoch).
    std::vector<std::int64_t> epochOrder(std::uint64_t seed, int epoch) const;

    /// Builds item `item` into row `slot` (and `slot + items` for simclr+tcn) of `batch`,
    /// drawing from `rng`. Throws core::FileError for an unreadable strip.
    void build(std::int64_t item, SampleRng& rng, Batch& batch, int slot) const;

private:
    StatesMethod m_method;
    std::vector<TrackStrip> m_strips;
    int m_imageSize;
    std::shared_ptr<StripCache> m_cache;
    std::vector<std::int64_t> m_cropStart; ///< SimCLR: first item of each strip
    std::int64_t m_items = 0;
};

} // namespace hp::ml
