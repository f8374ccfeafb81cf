// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace cv {
class Mat;
}

namespace hp::core {

class Feedback;

/// What a video is. Frame numbers everywhere are 0-based; for an EPIC frame folder index 0 is
/// `frame_0000000001.jpg`, so EPIC frame number = index + 1.
struct VideoInfo {
    /// Average frame rate as a fraction (59.94 fps = 60000/1001) and as a number.
    int fpsNumerator = 0;
    int fpsDenominator = 1;
    double fps = 0;
    /// Frames that can be read, exactly (counted from the packet index, not time x fps).
    std::int64_t frameCount = 0;
    /// Frame size in pixels as decoded (sample aspect ratio and rotation metadata are
    /// ignored: frames come out as stored).
    int width = 0;
    int height = 0;
    /// Codec name ("h264", "mpeg4", ...); "jpeg" or "png" for frame folders.
    std::string codec;
    /// Time from the first to the last frame plus one frame period, seconds.
    double durationSeconds = 0;
    bool isFrameFolder = false;
    /// True when the frame durations differ (beyond one tick of timestamp rounding).
    bool variableFrameRate = false;
};

/// How VideoReader::open reads a video.
struct VideoOpenOptions {
    /// Folder for the packet-index cache files (the project passes
    /// `<project>.data/video-index/`); empty: index in memory only. Created when needed.
    std::filesystem::path indexCacheDir;
    /// Decoder threads for sequential reading (readNext); 0 lets FFmpeg choose (frame
    /// threads, one per core).
    int decoderThreads = 0;
    /// Decoder threads for random access (frame()). One by default: frame threads must refill
    /// their pipeline after every seek, which costs 5-45% more CPU per seek (bench_video);
    /// their wall-clock p95 was better or worse depending on the machine's load. 0 (FFmpeg's
    /// choice) can cut latency on long GOPs when cores are idle. A second decoder is opened
    /// for this when the two counts differ.
    int seekDecoderThreads = 1;
    /// Frames the decoded-frame cache holds (YUV as decoded, about 1.5 bytes a pixel: 11 MiB
    /// at 456x256, 200 MiB at 1920x1080). Filled by frame(), not readNext(). A random access
    /// keeps the 32 frames before its target, so stepping back from there needs no decoding.
    /// 0 disables it (cold seeks then skip more work). Kept small on purpose: a large cache
    /// slows decoding (every held frame is a decoder buffer that cannot be reused).
    int decodedCacheFrames = 64;
    /// Frame rate reported for frame folders, which carry none (EPIC: 60000/1001 or 50/1).
    int frameFolderFpsNumerator = 60000;
    int frameFolderFpsDenominator = 1001;
    /// Progress ("bytes") and cancellation of the packet scan on the first open of a file;
    /// nullptr: none. Not kept after open() returns.
    Feedback* feedback = nullptr;
};

/// Counters for tests and benchmarks: how frames were obtained.
struct VideoReaderStats {
    std::int64_t seeks = 0;         ///< demuxer seeks (random access outside the GOP)
    std::int64_t decodedFrames = 0; ///< frames the decoder produced
    std::int64_t cacheHits = 0;     ///< frames served from the decoded-frame cache
    bool indexFromCache = false;    ///< the packet index came from the cache file
};

/// Frame-exact reader for video files (mp4, mkv, avi and anything else FFmpeg demuxes) and
/// EPIC-style frame folders (`frame_%010d.jpg` or `.png`, numbered from 1 without gaps).
///
/// Frame k is the same picture however it is reached: sequential readNext(), random frame(k),
/// stepping backwards. Files are indexed on first open (every video packet's timestamp and
/// keyframe flag, in presentation order; cached in `indexCacheDir`, validated against the
/// file's size and modification time); random access seeks to the nearest keyframe at or
/// before k and decodes forward, never computing positions from time x fps.
///
/// Not thread-safe: use one reader per thread (open() is cheap once the index is cached).
class VideoReader {
public:
    /// Opens a video file or a frame folder. Throws FileError naming the path when it is
    /// missing, not a video (garbage, truncated beyond repair, no video stream), or a frame
    /// folder is empty, has a gap or does not start at 1; InvalidArgument for bad options;
    /// CanceledError when `options.feedback` is cancelled during the scan.
    static std::unique_ptr<VideoReader> open(const std::filesystem::path& fileOrFrameFolder,
                                             const VideoOpenOptions& options = {});

    VideoReader(const VideoReader&) = delete;
    VideoReader& operator=(const VideoReader&) = delete;
    virtual ~VideoReader();

    const VideoInfo& info() const noexcept { return m_info; }
    const std::filesystem::path& path() const noexcept { return m_path; }

    /// Frame `index` (0-based) as a new BGR CV_8UC3 image owned by the caller (continuous
    /// rows; the buffer may extend a few bytes past the last pixel). Throws
    /// InvalidArgument when index is outside [0, frameCount) and FileError when the data of
    /// that frame is damaged. Does not move position().
    cv::Mat frame(std::int64_t index);
    /// The same into `out`, reusing its buffer when it is one this reader allocated with the
    /// right size (so a loop that passes the same Mat allocates once). A frame folder's images
    /// are decoded into a new buffer each time (imdecode would leave a reused one untouched on
    /// a damaged file).
    void frame(std::int64_t index, cv::Mat& out);

    /// Reads the frame at position() into `out` (reusing its buffer as frame() does) and
    /// advances; false at the end. Consecutive calls decode sequentially, as fast as plain
    /// decoding: this path does not fill the decoded-frame cache (use it for whole-video
    /// passes). On a FileError (damaged frame) position() stays at that frame;
    /// seek(position() + 1) skips it.
    bool readNext(cv::Mat& out);
    /// Advances past the frame at position() as readNext() does, without making its image: a
    /// file's frame is still decoded in sequence (later frames are predicted from it), only
    /// the colour conversion and copy are left out; a frame folder's file is not read at all.
    /// So a pass that needs a few frames of a stretch reads those and skips the others at the
    /// cost of plain decoding. False at the end. Throws FileError when a file's frame cannot
    /// be decoded, exactly where readNext() would (position() then stays at that frame); a
    /// damaged frame-folder file is not noticed.
    bool skipNext();
    /// Moves position() to `index` in [0, frameCount]; the next readNext() returns it.
    /// Throws InvalidArgument outside that range.
    void seek(std::int64_t index);
    std::int64_t position() const noexcept { return m_position; }

    /// Presentation time of frame `index` in seconds from the first frame (VFR-aware).
    /// Throws InvalidArgument outside [0, frameCount).
    double frameTime(std::int64_t index) const;

    /// The first frame that frame(index) would decode to reach `index`: `index` itself when
    /// no other frame is decoded on the way (it is cached, or every frame is a keyframe as in
    /// a frame folder), the frame after the current decode run's last one when the run goes
    /// on, else the keyframe it seeks to. The frames from there up to `index` then decode in
    /// order without a seek, so a caller can use them on the way (a scrub cache, showing the
    /// keyframe first). Throws InvalidArgument outside [0, frameCount).
    std::int64_t decodeFrom(std::int64_t index) const;

    virtual VideoReaderStats stats() const { return {}; }

protected:
    VideoReader(std::filesystem::path path, VideoInfo info);

    /// How a frame is asked for: Random (frame()) keeps what it decodes for stepping back,
    /// Sequential (readNext()) streams.
    enum class Access { Random, Sequential };

    /// Decodes frame `index` (already range-checked) into `out`.
    virtual void readFrame(std::int64_t index, cv::Mat& out, Access access) = 0;
    /// Moves a sequential read past frame `index` (already range-checked) without output.
    virtual void skipFrame(std::int64_t index) = 0;
    /// Seconds from the first frame to frame `index` (already range-checked).
    virtual double timeOf(std::int64_t index) const = 0;
    /// decodeFrom() of `index` (already range-checked); `index` unless overridden.
    virtual std::int64_t firstDecodedFor(std::int64_t index) const { return index; }

    void checkIndex(std::int64_t index, std::int64_t end) const;

private:
    std::filesystem::path m_path;
    VideoInfo m_info;
    std::int64_t m_position = 0;
};

/// The info of a video or frame folder, for the importer (builds and caches the index like
/// open()). Throws like VideoReader::open.
VideoInfo probeVideo(const std::filesystem::path& fileOrFrameFolder,
                     const VideoOpenOptions& options = {});

} // namespace hp::core
