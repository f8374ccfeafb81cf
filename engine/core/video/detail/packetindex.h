// SPDX-License-Identifier: GPL-3.0-or-later
// Private to engine/core/video: the frame/keyframe index of one video stream and its cache
// file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

struct AVFormatContext;

namespace hp::core {
class Feedback;
}

namespace hp::core::detail {

/// Where decoding can start: a keyframe packet, the timestamp to seek to, and the first frame
/// (display index) that decodes correctly from it.
struct SeekPoint {
    std::int64_t firstFrame = 0;
    std::int64_t pts = 0;
    std::int64_t dts = 0;
};

/// Every frame of one stream in presentation order, identified by its timestamp, plus the
/// keyframes. Frame k is the k-th timestamp; a decoded picture is frame k when its best-effort
/// timestamp equals framePts[k].
struct PacketIndex {
    std::vector<std::int64_t> framePts; ///< strictly increasing, stream time base
    std::vector<SeekPoint> seekPoints;  ///< increasing firstFrame, at least one if frames
    std::int64_t droppedPackets = 0;    ///< packets without timestamp, duplicate or corrupt

    /// Display index of timestamp `pts`, or -1 when no frame has it.
    std::int64_t frameOf(std::int64_t pts) const;
    /// Display index of the first frame with timestamp >= `pts` (framePts.size() if none).
    std::int64_t firstFrameFrom(std::int64_t pts) const;
    /// Position in seekPoints of the last seek point whose firstFrame <= `frame`.
    std::size_t seekPointFor(std::int64_t frame) const;
};

/// Identity of the file an index belongs to; a cached index is used only when all match.
struct FileStamp {
    std::uint64_t size = 0;
    std::int64_t mtimeNs = 0;
    std::int32_t streamIndex = 0;
    std::int32_t timeBaseNum = 0;
    std::int32_t timeBaseDen = 0;
};

/// Reads every packet of `streamIndex` (other streams are discarded) and builds the index.
/// Reports progress in bytes through `feedback` and polls its cancel flag; nullptr: silent.
/// A read error ends the scan early (a truncated file indexes the frames it has).
PacketIndex scanPackets(AVFormatContext& format, int streamIndex, Feedback* feedback);

/// Modification time of `file` in ns since the epoch; 0 when unknown.
std::int64_t modificationNs(const std::filesystem::path& file) noexcept;

/// A per-video cache file in `cacheDir`: `<file name>-<hash of the absolute path><extension>`,
/// so two videos of the same name in different folders never share one.
std::filesystem::path videoCachePath(const std::filesystem::path& cacheDir,
                                     const std::filesystem::path& video,
                                     std::string_view extension);

/// The index cache file for `video` in `cacheDir` (videoCachePath with `.hpvidx`).
std::filesystem::path indexCachePath(const std::filesystem::path& cacheDir,
                                     const std::filesystem::path& video);

/// The index stored in `cacheFile` when it exists, is intact (magic, version, sizes,
/// checksum) and was made for `stamp`; nullopt otherwise (the caller rebuilds it).
std::optional<PacketIndex> loadPacketIndex(const std::filesystem::path& cacheFile,
                                           const FileStamp& stamp);

/// Writes `index` for `stamp` to `cacheFile` atomically, creating the folder. Throws FileError.
void savePacketIndex(const std::filesystem::path& cacheFile, const FileStamp& stamp,
                     const PacketIndex& index);

} // namespace hp::core::detail
