// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/trackstrips.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/imaging/pillowresample.h"
#include "core/video/videoreader.h"

#include <opencv2/imgcodecs.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>

namespace hp::core {

std::string objectSegmentName(std::string_view video, int trackIndex, int segment)
{
    return str(video, "_01_", trackIndex, "_", segment);
}

std::string handSegmentName(std::string_view video, const HandTrack& track, int segment)
{
    return str(video, "_", track.start, "_", track.end, "_",
               track.side == HandSide::Left ? "l" : "r", "_", segment);
}

namespace {

cv::Mat resizedCrop(const cv::Mat& frame, const Box& px, PillowFilter filter)
{
    const cv::Mat cut = pillowCrop(frame, px.left, px.top, px.right, px.bottom);
    if (cut.empty())
        return cv::Mat::zeros(kCropSize, kCropSize, frame.type());
    return pillowResize(cut, {kCropSize, kCropSize}, filter);
}

} // namespace

cv::Mat stripCrop(const cv::Mat& frame, const Box& box)
{
    return resizedCrop(frame, box.scaled(frame.cols, frame.rows), PillowFilter::Lanczos);
}

Box makeSquare(const Box& b, int width, int height) noexcept
{
    const double side = std::max(b.width(), b.height());
    const Vec2 c = b.center();
    return {std::clamp(c.x - side / 2, 0.0, double(width)),
            std::clamp(c.y - side / 2, 0.0, double(height)),
            std::clamp(c.x + side / 2, 0.0, double(width)),
            std::clamp(c.y + side / 2, 0.0, double(height))};
}

cv::Mat handTrackCrop(const cv::Mat& frame, const Box& box)
{
    return resizedCrop(frame,
                       makeSquare(box.scaled(frame.cols, frame.rows), frame.cols, frame.rows),
                       PillowFilter::Bicubic);
}

namespace {

/// Writes the strip's JPEG with POSIX calls, so a failure says why (a full disk is ENOSPC,
/// or EFBIG over a file size limit); a strip that was not written whole is removed.
void writeStrip(const StripPlan& plan, const cv::Mat& image)
{
    std::vector<unsigned char> jpeg;
    if (!cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, kStripJpegQuality}))
        throw FileError(plan.file, "could not encode the strip as JPEG");
    const int fd = ::open(plan.file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        throw FileError(plan.file, str("cannot create the strip: ", std::strerror(errno)));
    int error = 0;
    for (std::size_t done = 0; done < jpeg.size() && error == 0;) {
        const ssize_t n = ::write(fd, jpeg.data() + done, jpeg.size() - done);
        if (n > 0)
            done += std::size_t(n);
        else if (n == 0 || errno != EINTR)
            error = n == 0 ? EIO : errno;
    }
    if (::close(fd) != 0 && error == 0)
        error = errno;
    if (error != 0) {
        ::unlink(plan.file.c_str());
        const bool full = error == ENOSPC || error == EFBIG || error == EDQUOT;
        throw FileError(plan.file,
                        str("writing the strip failed", full ? " (the disk may be full)" : "", ": ",
                            std::strerror(error), "; nothing of it was kept"));
    }
}

/// Decodes frames [first, last] on its own thread into a small queue of reused buffers.
class FramePump {
public:
    FramePump(VideoReader& video, std::int64_t first, std::int64_t last)
        : m_video(video)
        , m_last(last)
    {
        m_video.seek(first);
        m_thread = std::thread([this] { run(); });
    }
    FramePump(const FramePump&) = delete;
    FramePump& operator=(const FramePump&) = delete;
    ~FramePump()
    {
        {
            std::lock_guard lock(m_mutex);
            m_stop = true;
        }
        m_changed.notify_all();
        m_thread.join();
    }

    /// The next frame (its index and image), or false at the end. Rethrows a decode error.
    bool next(std::int64_t& index, cv::Mat& image)
    {
        std::unique_lock lock(m_mutex);
        m_changed.wait(lock, [&] { return !m_ready.empty() || m_done; });
        if (m_ready.empty()) {
            if (m_error)
                std::rethrow_exception(m_error);
            return false;
        }
        auto [at, frame] = std::move(m_ready.front());
        m_ready.pop_front();
        if (!image.empty())
            m_free.push_back(std::move(image)); // hand the previous buffer back
        index = at;
        image = std::move(frame);
        lock.unlock();
        m_changed.notify_all();
        return true;
    }

private:
    static constexpr std::size_t kDepth = 8;

    void run()
    {
        try {
            for (std::int64_t k = m_video.position(); k <= m_last; ++k) {
                cv::Mat buffer;
                {
                    std::unique_lock lock(m_mutex);
                    m_changed.wait(lock, [&] { return m_ready.size() < kDepth || m_stop; });
                    if (m_stop)
                        break;
                    if (!m_free.empty()) {
                        buffer = std::move(m_free.back());
                        m_free.pop_back();
                    }
                }
                if (!m_video.readNext(buffer))
                    throw FileError(m_video.path(),
                                    str("the video ends at frame ", k, ", before frame ", m_last,
                                        " that a crop needs"));
                {
                    std::lock_guard lock(m_mutex);
                    m_ready.emplace_back(k, std::move(buffer));
                }
                m_changed.notify_all();
            }
        } catch (...) {
            std::lock_guard lock(m_mutex);
            m_error = std::current_exception();
        }
        {
            std::lock_guard lock(m_mutex);
            m_done = true;
        }
        m_changed.notify_all();
    }

    VideoReader& m_video;
    std::int64_t m_last;
    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::deque<std::pair<std::int64_t, cv::Mat>> m_ready;
    std::vector<cv::Mat> m_free;
    std::exception_ptr m_error;
    bool m_stop = false;
    bool m_done = false;
    std::thread m_thread;
};

} // namespace

CropPassStats renderStrips(VideoReader& video, std::span<const StripPlan> strips,
                           std::vector<CropJob> jobs, Feedback& feedback)
{
    const auto start = std::chrono::steady_clock::now();
    CropPassStats stats;
    if (jobs.empty())
        return stats;
    std::vector<int> lastFrame(strips.size(), -1);
    for (const CropJob& job : jobs) {
        if (job.strip < 0 || std::size_t(job.strip) >= strips.size() || job.slot < 0 ||
            job.slot >= strips[std::size_t(job.strip)].slots)
            throw InvalidArgument("crop job", str("strip ", job.strip, " slot ", job.slot,
                                                  " is outside the planned strips"));
        lastFrame[std::size_t(job.strip)] = std::max(lastFrame[std::size_t(job.strip)], job.frame);
    }
    std::stable_sort(jobs.begin(), jobs.end(),
                     [](const CropJob& a, const CropJob& b) { return a.frame < b.frame; });
    const std::int64_t first = jobs.front().frame;
    const std::int64_t last = jobs.back().frame;
    if (first < 0 || last >= video.info().frameCount)
        throw FileError(video.path(),
                        str("decoding stops at frame ", video.info().frameCount,
                            " (the file is cut short or damaged?); crops need frames ", first, "..",
                            last));

    std::vector<cv::Mat> open(strips.size());
    FramePump pump(video, first, last);
    std::int64_t index = 0;
    cv::Mat frame;
    std::size_t next = 0;
    while (next < jobs.size() && pump.next(index, frame)) {
        feedback.throwIfCanceled();
        ++stats.framesDecoded;
        for (; next < jobs.size() && jobs[next].frame == index; ++next) {
            const CropJob& job = jobs[next];
            cv::Mat& strip = open[std::size_t(job.strip)];
            if (strip.empty())
                strip = cv::Mat::zeros(kCropSize, kCropSize * strips[std::size_t(job.strip)].slots,
                                       frame.type());
            const cv::Mat crop = job.style == CropStyle::Strip ? stripCrop(frame, job.box)
                                                               : handTrackCrop(frame, job.box);
            crop.copyTo(strip(cv::Rect(kCropSize * job.slot, 0, kCropSize, kCropSize)));
            ++stats.crops;
            if (lastFrame[std::size_t(job.strip)] == index) {
                // No job of a later frame lands here (jobs are sorted), so the strip is done
                // once this frame's jobs are; writing at the last job of the frame suffices.
                bool more = false;
                for (std::size_t k = next + 1; k < jobs.size() && jobs[k].frame == index; ++k)
                    more = more || jobs[k].strip == job.strip;
                if (!more) {
                    writeStrip(strips[std::size_t(job.strip)], strip);
                    strip.release();
                    ++stats.strips;
                }
            }
        }
        feedback.setProgress(double(index - first + 1), double(last - first + 1), "frames");
    }
    if (next < jobs.size())
        throw FileError(video.path(), str("the video ended before frame ", jobs[next].frame));
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

} // namespace hp::core
