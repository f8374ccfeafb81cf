// SPDX-License-Identifier: GPL-3.0-or-later
// Mined track strips as the state-feature datasets read them (reference.md §1d (i)): one RGB
// image per track segment, `crop * L` wide and `crop` high (crop = 128), crop k at
// x in [crop·k, crop·k + crop); the hand strip has the same layout and is black where the
// sample has no hand.
#pragma once

#include "core/geom/box.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace hp::ml {

/// One track segment: its strips and the per-sample metadata the samplers need.
struct TrackStrip {
    std::string name;           ///< "P01_01_01_0_0"
    std::string video;          ///< "P01_01"
    std::string participant;    ///< "P01"
    std::int64_t segmentId = 0; ///< project row id (0 when not from a project)
    std::filesystem::path objectStrip;
    std::filesystem::path handStrip;             ///< empty when the segment has no hand strip
    int length = 0;                              ///< L, the number of crops
    std::vector<core::Box> objects;              ///< raw object box of each sample (normalised)
    std::vector<std::optional<core::Box>> hands; ///< raw associated hand box of each sample
    std::vector<int> handValid;                  ///< ascending positions k with hands[k] set
};

/// Checks a strip list: lengths >= 1, metadata sizes equal to `length`, handValid consistent
/// with `hands`. Throws core::InvalidArgument naming the segment.
void validateStrips(const std::vector<TrackStrip>& strips);

/// Decoded strips and crops (8-bit RGB), shared between loader threads, with one LRU bound on
/// the bytes kept (whole strips and single crops are separate entries). Each is decoded once
/// per residency; a strip's width must be `length` crops of its height. Thread-safe; decoding
/// runs outside the lock.
class StripCache {
public:
    explicit StripCache(std::size_t maxBytes = std::size_t(512) << 20);

    /// The decoded strip at `path` (CV_8UC3, RGB). Throws core::FileError when it is missing,
    /// not an image, or not `length` square crops wide.
    std::shared_ptr<const cv::Mat> strip(const std::filesystem::path& path, int length);

    /// Crops `ks` (each in [0, length)) of the strip at `path`, in that order: the pixels of
    /// stripCrop(*strip(path, length), k), each crop owning its memory and cached on its own
    /// (callers must not write to them). A JPEG strip is decoded only across the columns from
    /// the first to the last crop asked for, one MCU wider on each side, so that chroma
    /// upsampling sees the neighbours a full decode sees (bit-identical, tested): the entropy
    /// decoding still reads the whole file, the inverse DCT and colour conversion run only on
    /// those columns. Other formats are decoded whole. Throws core::FileError like strip(), and
    /// for corrupt or truncated JPEG data; core::InvalidArgument for a k out of range.
    std::vector<cv::Mat> crops(const std::filesystem::path& path, int length,
                               const std::vector<int>& ks);

    std::size_t bytes() const;

private:
    struct Entry {
        std::shared_ptr<const cv::Mat> image;
        std::list<std::string>::iterator position;
    };
    /// The cached image under `key`, made most recent, or nullptr. Needs m_mutex held.
    std::shared_ptr<const cv::Mat> findLocked(const std::string& key);
    /// Keeps `image` under `key` (unless one is there already, which is returned instead) and
    /// evicts the least recent entries down to the byte bound. Needs m_mutex held.
    std::shared_ptr<const cv::Mat> insertLocked(const std::string& key,
                                                std::shared_ptr<const cv::Mat> image);
    std::size_t m_maxBytes;
    mutable std::mutex m_mutex;
    std::unordered_map<std::string, Entry> m_entries;
    std::list<std::string> m_recent; ///< most recent first
    std::size_t m_bytes = 0;
};

/// Crop k of a strip (a view, no copy): the k-th square of side strip.rows.
cv::Mat stripCrop(const cv::Mat& strip, int k);

/// Writes a strip (RGB crops side by side) as the miners do, for tests and tools: JPEG at
/// quality 95 or PNG by extension. Throws core::FileError.
void writeStrip(const std::filesystem::path& path, const std::vector<cv::Mat>& rgbCrops);

} // namespace hp::ml
