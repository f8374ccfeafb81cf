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

/// The pixel box `px` cut with Pillow's crop and resized into `slot` (128x128, possibly a view
/// into a strip). The crop is read in place when it lies inside the frame; only one reaching
/// outside is copied, with its zero padding, into `padded`.
void cropInto(const cv::Mat& frame, const Box& px, PillowFilter filter, cv::Mat& slot,
              PillowResizer& resizer, cv::Mat& padded)
{
    const cv::Rect rect = pillowCropRect(px.left, px.top, px.right, px.bottom);
    if (rect.empty()) {
        slot.setTo(cv::Scalar::all(0));
    } else if ((rect & cv::Rect(0, 0, frame.cols, frame.rows)) == rect) {
        resizer.resize(frame(rect), slot, filter);
    } else {
        pillowCrop(frame, rect, padded);
        resizer.resize(padded, slot, filter);
    }
}

/// The pixel box of a crop of `style` for the normalised `box` (handTrackCrop makes it square).
Box cropPixels(const cv::Mat& frame, const Box& box, CropStyle style)
{
    const Box px = box.scaled(frame.cols, frame.rows);
    return style == CropStyle::Strip ? px : makeSquare(px, frame.cols, frame.rows);
}

PillowFilter cropFilter(CropStyle style)
{
    return style == CropStyle::Strip ? PillowFilter::Lanczos : PillowFilter::Bicubic;
}

cv::Mat crop(const cv::Mat& frame, const Box& box, CropStyle style)
{
    cv::Mat out(kCropSize, kCropSize, frame.type());
    PillowResizer resizer(2);
    cv::Mat padded;
    cropInto(frame, cropPixels(frame, box, style), cropFilter(style), out, resizer, padded);
    return out;
}

} // namespace

cv::Mat stripCrop(const cv::Mat& frame, const Box& box)
{
    return crop(frame, box, CropStyle::Strip);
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
    return crop(frame, box, CropStyle::HandTrack);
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

/// Decodes frames [needed.front(), needed.back()] on its own thread, in order: the needed ones
/// into a small queue of reused buffers, the others only skipped (decoded, not converted).
/// Stops early when `feedback` is cancelled.
class FramePump {
public:
    FramePump(VideoReader& video, std::vector<std::int64_t> needed, const Feedback& feedback)
        : m_video(video)
        , m_needed(std::move(needed))
        , m_feedback(feedback)
    {
        m_video.seek(m_needed.front());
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

    /// The next needed frame (its index and image), or false at the end or once cancelled.
    /// Rethrows a decode error.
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
            for (const std::int64_t wanted : m_needed) {
                while (m_video.position() < wanted) {
                    if (m_feedback.isCanceled())
                        throw CanceledError();
                    if (!m_video.skipNext())
                        ended(wanted);
                }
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
                    ended(wanted);
                {
                    std::lock_guard lock(m_mutex);
                    m_ready.emplace_back(wanted, std::move(buffer));
                }
                m_changed.notify_all();
            }
        } catch (const CanceledError&) {
            // next() answers false; the caller polls the feedback itself.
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

    [[noreturn]] void ended(std::int64_t wanted) const
    {
        throw FileError(m_video.path(), str("the video ends at frame ", m_video.position(),
                                            ", before frame ", wanted, " that a crop needs"));
    }

    VideoReader& m_video;
    const std::vector<std::int64_t> m_needed; ///< ascending, without repeats
    const Feedback& m_feedback;
    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::deque<std::pair<std::int64_t, cv::Mat>> m_ready;
    std::vector<cv::Mat> m_free;
    std::exception_ptr m_error;
    bool m_stop = false;
    bool m_done = false;
    std::thread m_thread;
};

/// Strip images: a strip is cut in a buffer left by a finished one when one is wide enough, so
/// a pass allocates (and page-faults) only as many buffers as strips are open at a time.
class StripBuffers {
public:
    /// A 128 x `width` image of `type` with undefined pixels.
    cv::Mat take(int width, int type)
    {
        const auto it = std::find_if(m_free.begin(), m_free.end(), [&](const cv::Mat& m) {
            return m.cols >= width && m.type() == type;
        });
        if (it == m_free.end())
            return cv::Mat(kCropSize, width, type);
        cv::Mat buffer = std::move(*it);
        m_free.erase(it);
        return buffer.colRange(0, width);
    }
    /// Returns the buffer of a finished strip.
    void give(cv::Mat&& strip)
    {
        cv::Size whole;
        cv::Point offset;
        strip.locateROI(whole, offset);
        strip.adjustROI(0, 0, 0, whole.width - strip.cols); // the whole buffer again
        m_free.push_back(std::move(strip));
    }

private:
    std::vector<cv::Mat> m_free;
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
    // Slots that no crop fills stay black; every other one is overwritten whole.
    std::vector<std::vector<bool>> filled(strips.size());
    for (const CropJob& job : jobs) {
        if (job.strip < 0 || std::size_t(job.strip) >= strips.size() || job.slot < 0 ||
            job.slot >= strips[std::size_t(job.strip)].slots)
            throw InvalidArgument("crop job", str("strip ", job.strip, " slot ", job.slot,
                                                  " is outside the planned strips"));
        lastFrame[std::size_t(job.strip)] = std::max(lastFrame[std::size_t(job.strip)], job.frame);
        std::vector<bool>& slots = filled[std::size_t(job.strip)];
        slots.resize(std::size_t(strips[std::size_t(job.strip)].slots));
        slots[std::size_t(job.slot)] = true;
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
    std::vector<std::int64_t> needed;
    for (const CropJob& job : jobs)
        if (needed.empty() || needed.back() != job.frame)
            needed.push_back(job.frame);

    std::vector<cv::Mat> open(strips.size());
    StripBuffers buffers;
    PillowResizer resizer;
    cv::Mat padded;
    FramePump pump(video, std::move(needed), feedback);
    std::int64_t index = 0;
    cv::Mat frame;
    std::size_t next = 0;
    while (next < jobs.size() && pump.next(index, frame)) {
        feedback.throwIfCanceled();
        for (; next < jobs.size() && jobs[next].frame == index; ++next) {
            const CropJob& job = jobs[next];
            const std::size_t s = std::size_t(job.strip);
            cv::Mat& strip = open[s];
            if (strip.empty()) {
                strip = buffers.take(kCropSize * strips[s].slots, frame.type());
                for (int slot = 0; slot < strips[s].slots; ++slot)
                    if (!filled[s][std::size_t(slot)])
                        strip.colRange(kCropSize * slot, kCropSize * (slot + 1))
                            .setTo(cv::Scalar::all(0));
            }
            cv::Mat slot = strip.colRange(kCropSize * job.slot, kCropSize * (job.slot + 1));
            cropInto(frame, cropPixels(frame, job.box, job.style), cropFilter(job.style), slot,
                     resizer, padded);
            ++stats.crops;
            if (lastFrame[s] == index) {
                // No job of a later frame lands here (jobs are sorted), so the strip is done
                // once this frame's jobs are; writing at the last job of the frame suffices.
                bool more = false;
                for (std::size_t k = next + 1; k < jobs.size() && jobs[k].frame == index; ++k)
                    more = more || jobs[k].strip == job.strip;
                if (!more) {
                    writeStrip(strips[s], strip);
                    buffers.give(std::move(strip));
                    strip = cv::Mat();
                    ++stats.strips;
                }
            }
        }
        feedback.setProgress(double(index - first + 1), double(last - first + 1), "frames");
    }
    feedback.throwIfCanceled();
    if (next < jobs.size())
        throw FileError(video.path(), str("the video ended before frame ", jobs[next].frame));
    // Every frame from the first needed one to the last was decoded (read or skipped).
    stats.framesDecoded = last - first + 1;
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

} // namespace hp::core
