// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"
#include "core/tracks/minedtrack.h"

#include <QString>

#include <cstdint>
#include <span>
#include <vector>

namespace hp::ui {

/// A video's hand-object detections in a compact read-only form for drawing and timeline
/// lanes: boxes as float32 (exactly the values the HOA stores), 36 bytes a hand, 20 an object,
/// plus 8 bytes a frame, so an hour at 60 fps fits in about 30 MB. Frames are 0-based HOA list
/// indices (EPIC frame number - 1); a frame without a stored row has no detections.
/// Not thread-safe for writes; const use from several threads is fine.
class VideoDetections {
public:
    struct Hand {
        float left, top, right, bottom;
        float score;
        float offsetX, offsetY;
        core::HandState state;
        core::HandSide side;
    };
    struct Object {
        float left, top, right, bottom;
        float score;
    };

    /// Appends frame `frameIndex`'s detections; indices must increase (gaps are frames without
    /// detections). Throws core::InvalidArgument for a negative or non-increasing index.
    void add(std::int64_t frameIndex, const core::FrameDetections& frame);
    /// Extends the frame count to at least `frameCount` (frames without detections).
    void resize(std::int64_t frameCount);

    /// Frames covered (the last stored index + 1, or what resize() asked for).
    std::int64_t frameCount() const noexcept { return std::int64_t(m_handBegin.size()) - 1; }
    bool empty() const noexcept { return m_hands.empty() && m_objects.empty(); }
    std::span<const Hand> hands(std::int64_t frameIndex) const noexcept;
    std::span<const Object> objects(std::int64_t frameIndex) const noexcept;
    /// Frame `frameIndex` as the engine type (frameNumber = index + 1); empty outside.
    core::FrameDetections frame(std::int64_t frameIndex) const;

    std::int64_t handTotal() const noexcept { return std::int64_t(m_hands.size()); }
    std::int64_t objectTotal() const noexcept { return std::int64_t(m_objects.size()); }

private:
    std::vector<Hand> m_hands;
    std::vector<Object> m_objects;
    /// Frame i's hands are m_hands[m_handBegin[i] .. m_handBegin[i+1]); same for objects.
    std::vector<std::uint32_t> m_handBegin{0};
    std::vector<std::uint32_t> m_objectBegin{0};
};

/// One stored crop strip pair of a track segment (reference §1d): crop k of the segment at
/// x in [s k, s k + s) of an image s pixels high (s = 128), the hand strip black where no hand.
struct TrackStrip {
    QString objectPath; ///< absolute path of the object strip image; empty when not rendered
    QString handPath;   ///< absolute path of the hand strip image; empty when not rendered
    int firstSample = 0;
    int sampleCount = 0;
};

/// One mined object track as the browser shows it.
struct TrackSpan {
    std::int64_t trackId = 0; ///< tracks.id in the project (0 when not stored)
    int trackIndex = 0;       ///< per-video track number (the mined track id drawn on boxes)
    int startFrame = 0;       ///< first entry's frame, 0-based
    int endFrame = 0;         ///< last entry's frame, 0-based, inclusive
    /// Every matched frame: [frame, object index in that frame's detections], frame order.
    std::vector<core::TrackEntry> entries;
    /// The samples as `handprobe mine` stored them (frame, raw object, hand, crop boxes);
    /// empty when the track was not stored with them.
    std::vector<core::ObjectTrackSample> samples;
    /// The crop strips of its segments, in segment order.
    std::vector<TrackStrip> strips;
};

/// An EPIC narration segment, converted to 0-based frames.
struct NarrationSpan {
    int startFrame = 0; ///< inclusive
    int endFrame = 0;   ///< inclusive
    QString verb;
    QString noun;
    QString narration;
};

/// A frame that carries an annotation (a labelled state crop, an EPIC-ROI frame).
struct FrameMark {
    enum class Kind { StateLabel, Roi };
    int frame = 0; ///< 0-based
    Kind kind = Kind::StateLabel;
    QString label; ///< "open, close" or "P01_11_frame_0000003280 (4 regions)"
};

/// Everything the browser draws for one video, loaded once per video off the GUI thread.
class VideoAnnotations {
public:
    VideoDetections detections;
    /// Sorted by startFrame (then trackIndex).
    std::vector<TrackSpan> tracks;
    std::vector<NarrationSpan> narrations; ///< sorted by startFrame
    std::vector<FrameMark> marks;          ///< sorted by frame

    /// Sorts the lists and builds the object → track lookup; call once after filling them.
    void finish();
    /// The row in `tracks` of the track that holds object `objectIndex` of frame `frame`, or -1.
    int trackOfObject(int frame, int objectIndex) const noexcept;
    /// The row in `tracks` with this trackId / trackIndex, or -1.
    int rowOfTrackId(std::int64_t trackId) const noexcept;
    int rowOfTrackIndex(int trackIndex) const noexcept;

private:
    struct Link {
        int frame;
        int object;
        int row;
    };
    std::vector<Link> m_links; ///< sorted by (frame, object)
};

} // namespace hp::ui
