// SPDX-License-Identifier: GPL-3.0-or-later
// The items ACP trains on (reference §5.1 "Items", §2.3): every frame with a contact hand, its
// image kept in memory at the training resolution, and the participant-balanced epoch order.
// Torch-free.
#pragma once

#include "core/geom/detections.h"
#include "core/tracks/acpframes.h"

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hp::core {
class Feedback;
}

namespace hp::ml {

class SampleRng;

/// One video to learn from: its media and its HOA detections (entry i is frame index i).
struct AcpVideoSource {
    std::string videoId;
    std::string participantId;
    std::filesystem::path media; ///< a video file or an EPIC frame folder
    std::vector<core::FrameDetections> detections;
};

struct AcpDatasetOptions {
    bool contactOnly = true; ///< the `--contact` metadata (false: --no-contact-filter)
    int width = 456;         ///< frames are resized to this (the EPIC rgb_frames size)
    int height = 256;
    /// Items kept at most (evenly spread over the frame list): bounds memory, about 40 KB a
    /// frame as JPEG.
    std::int64_t maxItems = 20000;
    int jpegQuality = 95;
};

/// The ACP items of a set of videos. Images are stored encoded (JPEG from videos, PNG from
/// fromImages) and decoded on access. Read-only after construction; image() is thread-safe.
class AcpDataset {
public:
    AcpDataset() = default;

    /// The items of every video: acpFrames(detections, contactOnly), the frames with at least
    /// one hand, their images read in frame order (a VideoReader per video). Feedback:
    /// progress in frames read; cancellation between frames. Throws core::FileError for an
    /// unreadable video or a detection list longer than the video, CanceledError.
    static AcpDataset build(const std::vector<AcpVideoSource>& videos,
                            const AcpDatasetOptions& options, core::Feedback& feedback);

    /// Items from images in memory (CV_8UC3 RGB, stored losslessly), for tests and tools.
    /// Throws core::InvalidArgument when the lists differ in length or an image is not RGB.
    static AcpDataset fromImages(const std::vector<cv::Mat>& rgbImages,
                                 const std::vector<core::AcpFrame>& records,
                                 const std::vector<std::string>& participants);

    std::size_t size() const noexcept { return m_records.size(); }
    bool empty() const noexcept { return m_records.empty(); }
    const core::AcpFrame& record(std::size_t i) const { return m_records.at(i); }
    const std::string& participant(std::size_t i) const { return m_participants.at(m_owner.at(i)); }
    const std::string& videoId(std::size_t i) const { return m_videos.at(m_video.at(i)); }
    /// The distinct participants, sorted.
    std::vector<std::string> participants() const;
    /// Item `i`'s frame as CV_8UC3 RGB. Throws core::Error when the stored bytes do not decode.
    cv::Mat image(std::size_t i) const;
    /// Bytes held by the encoded images.
    std::size_t memoryBytes() const noexcept;

    /// `length_based_sampling` (§5.1): `count` item indices drawn without replacement with
    /// probability ∝ 1 / (items of the item's participant), so each participant is equally
    /// likely. When count exceeds the items, the draw restarts on a full pool (rounds). Uses
    /// the Efraimidis–Spirakis keys log(u)/w, which give the same distribution as drawing one
    /// by one.
    std::vector<std::int64_t> balancedOrder(std::int64_t count, SampleRng& rng) const;

    /// Items drawn uniformly with replacement (the validation draw of §5.1).
    std::vector<std::int64_t> uniformDraw(std::int64_t count, SampleRng& rng) const;

private:
    std::vector<core::AcpFrame> m_records;
    std::vector<std::vector<std::uint8_t>> m_encoded;
    std::vector<std::size_t> m_owner; ///< participant index per item
    std::vector<std::size_t> m_video; ///< video index per item
    std::vector<std::string> m_participants;
    std::vector<std::string> m_videos;
};

} // namespace hp::ml
