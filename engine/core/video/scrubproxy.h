// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace cv {
class Mat;
}

namespace hp::core {

class Feedback;
class VideoReader;

/// How buildScrubProxy encodes.
struct ScrubProxyOptions {
    /// Largest proxy frame: a larger video is scaled down (aspect kept) to fit, a smaller one
    /// is stored at full size. 960x540 is about what a browser view shows of 1080p.
    int maxWidth = 960;
    int maxHeight = 540;
    /// JPEG quality (1..100).
    int jpegQuality = 85;
};

/// An all-intra copy of a video for exact scrubbing: every frame is its own JPEG, so frame k
/// costs one read and one JPEG decode (about 1 ms at 456x256) wherever the previous request
/// was, where the real decoder may need a whole GOP. Frame k of the proxy is frame k of the
/// video (built from VideoReader's frame-exact sequential read), at proxy quality and size.
///
/// File (`.hpscrub`, little endian): a 48-byte header (magic, version, proxy width and height,
/// frame count, the source file's size and mtime in ns), the JPEGs back to back, an index of
/// (offset, size, FNV-1a of the JPEG) per frame, and a 24-byte footer (index offset, FNV-1a of
/// header and index, end magic). Written atomically; a proxy whose source changed (size or
/// mtime), whose structure does not add up, or whose JPEG fails its checksum is refused.
///
/// Not thread-safe: one ScrubProxy per thread (open() is cheap: it reads header and index).
class ScrubProxy {
public:
    /// The proxy `proxyFile` of `video` when it exists, is intact and was built from the
    /// current `video` (size and mtime) with `frameCount` frames; nullptr otherwise, with the
    /// reason (one line naming the file) in `*whyNot` when given. Never throws for bad data;
    /// memory is bounded (at most 16M frames, 64 MiB per JPEG).
    static std::unique_ptr<ScrubProxy> open(const std::filesystem::path& proxyFile,
                                            const std::filesystem::path& video,
                                            std::int64_t frameCount, std::string* whyNot = nullptr);

    ScrubProxy(const ScrubProxy&) = delete;
    ScrubProxy& operator=(const ScrubProxy&) = delete;
    ~ScrubProxy();

    /// Proxy frame size in pixels (the video's, or scaled down to fit the build options).
    int width() const noexcept { return m_width; }
    int height() const noexcept { return m_height; }
    std::int64_t frameCount() const noexcept { return std::int64_t(m_entries.size()); }
    const std::filesystem::path& file() const noexcept { return m_file; }

    /// Proxy frame `index` as BGR CV_8UC3 (width() x height()) into `out`. Throws
    /// InvalidArgument outside [0, frameCount()) and FileError naming the file and frame when
    /// it cannot be read, fails its checksum or does not decode to the proxy's size (the
    /// caller then stops trusting the proxy).
    void frame(std::int64_t index, cv::Mat& out);

private:
    struct Entry {
        std::uint64_t offset = 0;
        std::uint64_t size = 0;
        std::uint64_t hash = 0;
    };
    ScrubProxy() = default;

    std::filesystem::path m_file;
    int m_fd = -1;
    int m_width = 0;
    int m_height = 0;
    std::vector<Entry> m_entries;
    std::vector<unsigned char> m_buffer; ///< the JPEG being decoded, reused
};

/// The folder of a project's scrub proxies: `<project>.data/proxies/` for the project data
/// folder `projectDataDir` (db::Project::dataDir()). The one place the GUI players and the
/// `handprobe proxies` command agree on it.
std::filesystem::path scrubProxyDir(const std::filesystem::path& projectDataDir);

/// The proxy file of `video` in `proxyDir` (the project passes scrubProxyDir()):
/// `<file name>-<hash of the absolute path>.hpscrub`.
std::filesystem::path scrubProxyPath(const std::filesystem::path& proxyDir,
                                     const std::filesystem::path& video);

/// Builds the proxy of `source`'s video into `proxyFile` (atomically, creating the folder):
/// reads every frame in order (from frame 0; moves the reader's position), scales it to fit
/// the options and encodes it. Reports progress in frames and polls `feedback` for cancel
/// (CanceledError; nothing is left behind). Throws InvalidArgument for a frame folder (its
/// frames are all-intra already) or bad options, FileError when a frame cannot be decoded or
/// the file cannot be written. Runs at the speed of sequential decoding plus one JPEG encode
/// per frame.
void buildScrubProxy(VideoReader& source, const std::filesystem::path& proxyFile,
                     const ScrubProxyOptions& options, Feedback& feedback);

/// What ensureScrubProxy found or did.
enum class ScrubProxyState {
    UpToDate,       ///< the proxy was valid: nothing written
    Built,          ///< built (it was missing, stale or damaged, or the build was forced)
    BuiltElsewhere, ///< another builder held the proxy's lock and left a valid proxy
    NotNeeded,      ///< a frame folder: its frames are all-intra already
};

/// The outcome of ensureScrubProxy for one video.
struct ScrubProxyReport {
    ScrubProxyState state = ScrubProxyState::UpToDate;
    /// Why it was built: ScrubProxy::open's refusal without the file name ("no proxy yet",
    /// "built from another version of the video ..."), or "rebuild forced".
    std::string reason;
    std::int64_t frames = 0; ///< frames in the proxy
    std::uint64_t bytes = 0; ///< the proxy file's size
    double seconds = 0;      ///< wall time of the build (0 when nothing was built)
};

/// Makes `proxyFile` a valid proxy of `source`'s video: leaves a valid one alone (unless
/// `force`), else builds it with buildScrubProxy (same errors, same cancellation: nothing
/// half-written is left). While it checks and builds it holds an exclusive lock on
/// `proxyFile` + ".lock" (flock: it excludes other processes and other opens in this
/// process; the file is removed afterwards), so two builders of one proxy (the GUI's lazy
/// builder, a `handprobe proxies` run or the GUI's proxies job) never build it twice: the
/// second waits, polling `feedback` for cancel every 100 ms, then finds the first one's proxy
/// valid (BuiltElsewhere). Blocking; one call per thread.
ScrubProxyReport ensureScrubProxy(VideoReader& source, const std::filesystem::path& proxyFile,
                                  const ScrubProxyOptions& options, bool force, Feedback& feedback);

} // namespace hp::core
