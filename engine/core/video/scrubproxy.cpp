// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/video/scrubproxy.h"

#include "core/base/bytes.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/video/detail/packetindex.h"
#include "core/video/videoreader.h"

#include <opencv2/core/mat.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace hp::core {
namespace {

constexpr char kMagic[8] = {'H', 'P', 'S', 'C', 'R', 'U', 'B', '\n'};
constexpr char kEndMagic[8] = {'H', 'P', 'S', 'C', 'E', 'N', 'D', '\n'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 48;
constexpr std::size_t kEntryBytes = 24;
constexpr std::size_t kFooterBytes = 24;
/// Bounds on what a file may claim, so a hostile header cannot make us allocate much.
constexpr std::uint64_t kMaxFrames = std::uint64_t(1) << 24;
constexpr std::uint64_t kMaxJpegBytes = std::uint64_t(64) << 20;
constexpr int kMaxSide = 16384;
/// The build writes in chunks of about this size.
constexpr std::size_t kWriteChunk = std::size_t(1) << 20;

/// Reads exactly `size` bytes at `offset`; false on a short read or an error.
bool readAt(int fd, std::uint64_t offset, void* data, std::size_t size)
{
    auto* out = static_cast<char*>(data);
    while (size > 0) {
        const ssize_t n = ::pread(fd, out, size, off_t(offset));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return false;
        out += n;
        offset += std::uint64_t(n);
        size -= std::size_t(n);
    }
    return true;
}

std::string header(int width, int height, std::uint64_t frames, std::uint64_t sourceSize,
                   std::int64_t sourceMtimeNs)
{
    std::string out(kMagic, sizeof kMagic);
    appendBytes(out, kVersion);
    appendBytes(out, std::uint32_t(width));
    appendBytes(out, std::uint32_t(height));
    appendBytes(out, std::uint32_t(0));
    appendBytes(out, frames);
    appendBytes(out, sourceSize);
    appendBytes(out, sourceMtimeNs);
    return out;
}

/// An exclusive flock on a lock file beside one proxy, held while a builder checks and builds
/// it. flock, not fcntl: two opens in one process exclude each other too (the GUI's lazy
/// builder and its proxies job). The holder removes the file on release; a waiter woken on a
/// removed file (its inode is no longer the one the name points at) locks the new one.
class BuildLock {
public:
    /// Takes the lock on `file`, waiting while another holds it (`waited` is then set),
    /// polling `feedback` for cancel. Throws FileError when the file cannot be made or locked.
    BuildLock(fs::path file, Feedback& feedback, bool& waited)
        : m_file(std::move(file))
    {
        for (;;) {
            m_fd = ::open(m_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
            if (m_fd < 0)
                throw FileError(m_file,
                                str("cannot create the build lock: ", std::strerror(errno)));
            while (::flock(m_fd, LOCK_EX | LOCK_NB) != 0) {
                const int error = errno;
                if (error != EWOULDBLOCK && error != EINTR)
                    fail(str("cannot lock: ", std::strerror(error)));
                waited = true;
                if (feedback.isCanceled())
                    fail({}); // throws CanceledError
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
            struct stat held {};
            struct stat named {};
            if (::fstat(m_fd, &held) == 0 && ::stat(m_file.c_str(), &named) == 0 &&
                held.st_dev == named.st_dev && held.st_ino == named.st_ino)
                return;
            ::close(m_fd); // the last holder removed it while we waited
        }
    }
    BuildLock(const BuildLock&) = delete;
    BuildLock& operator=(const BuildLock&) = delete;
    ~BuildLock()
    {
        ::unlink(m_file.c_str()); // while still held, so no one locks a name about to vanish
        ::close(m_fd);
    }

private:
    /// Closes the file and throws FileError with `reason`, or CanceledError when it is empty.
    [[noreturn]] void fail(const std::string& reason)
    {
        ::close(m_fd);
        if (reason.empty())
            throw CanceledError();
        throw FileError(m_file, reason);
    }

    fs::path m_file;
    int m_fd = -1;
};

/// ScrubProxy::open's reason without the file name it starts with.
std::string withoutFile(const std::string& whyNot, const fs::path& proxyFile)
{
    const std::string prefix = proxyFile.string() + ": ";
    return whyNot.rfind(prefix, 0) == 0 ? whyNot.substr(prefix.size()) : whyNot;
}

} // namespace

fs::path scrubProxyDir(const fs::path& projectDataDir)
{
    return projectDataDir / "proxies";
}

fs::path scrubProxyPath(const fs::path& proxyDir, const fs::path& video)
{
    return detail::videoCachePath(proxyDir, video, ".hpscrub");
}

std::unique_ptr<ScrubProxy> ScrubProxy::open(const fs::path& proxyFile, const fs::path& video,
                                             std::int64_t frameCount, std::string* whyNot)
{
    const auto refuse = [&](std::string_view why) -> std::unique_ptr<ScrubProxy> {
        if (whyNot)
            *whyNot = str(proxyFile.string(), ": ", why);
        return nullptr;
    };
    std::error_code ec;
    const std::uint64_t sourceSize = fs::file_size(video, ec);
    if (ec)
        return refuse(str("source video ", video.string(), " cannot be read"));
    if (!fs::is_regular_file(proxyFile, ec))
        return refuse("no proxy yet");
    const std::uint64_t fileSize = fs::file_size(proxyFile, ec);
    if (ec || fileSize < kHeaderBytes + kFooterBytes)
        return refuse("truncated (shorter than header and footer)");

    std::unique_ptr<ScrubProxy> proxy(new ScrubProxy);
    proxy->m_file = proxyFile;
    proxy->m_fd = ::open(proxyFile.c_str(), O_RDONLY | O_CLOEXEC);
    if (proxy->m_fd < 0)
        return refuse(str("cannot open: ", std::strerror(errno)));
    char head[kHeaderBytes];
    char foot[kFooterBytes];
    if (!readAt(proxy->m_fd, 0, head, sizeof head) ||
        !readAt(proxy->m_fd, fileSize - kFooterBytes, foot, sizeof foot))
        return refuse("cannot read header or footer");
    if (std::memcmp(head, kMagic, sizeof kMagic) != 0 ||
        std::memcmp(foot + 16, kEndMagic, sizeof kEndMagic) != 0)
        return refuse("not a scrub proxy, or cut short (magic)");
    if (readBytes<std::uint32_t>(head + 8) != kVersion)
        return refuse("unknown version");
    const auto width = readBytes<std::uint32_t>(head + 12);
    const auto height = readBytes<std::uint32_t>(head + 16);
    const auto frames = readBytes<std::uint64_t>(head + 24);
    if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide || frames > kMaxFrames)
        return refuse(str("implausible size ", width, "x", height, " or ", frames, " frames"));
    if (readBytes<std::uint64_t>(head + 32) != sourceSize ||
        readBytes<std::int64_t>(head + 40) != detail::modificationNs(video))
        return refuse("built from another version of the video (size or mtime differ)");
    if (std::int64_t(frames) != frameCount)
        return refuse(str("holds ", frames, " frames, the video ", frameCount));
    const auto indexOffset = readBytes<std::uint64_t>(foot);
    if (indexOffset < kHeaderBytes || indexOffset + frames * kEntryBytes + kFooterBytes != fileSize)
        return refuse("index offset does not match the file size");

    std::string index(frames * kEntryBytes, '\0');
    if (!readAt(proxy->m_fd, indexOffset, index.data(), index.size()))
        return refuse("cannot read the index");
    if (readBytes<std::uint64_t>(foot + 8) != fnv1a(std::string(head, sizeof head) + index))
        return refuse("header or index checksum mismatch");
    proxy->m_entries.resize(frames);
    std::uint64_t expected = kHeaderBytes;
    for (std::uint64_t k = 0; k < frames; ++k) {
        Entry& e = proxy->m_entries[k];
        e.offset = readBytes<std::uint64_t>(index.data() + k * kEntryBytes);
        e.size = readBytes<std::uint64_t>(index.data() + k * kEntryBytes + 8);
        e.hash = readBytes<std::uint64_t>(index.data() + k * kEntryBytes + 16);
        if (e.offset != expected || e.size == 0 || e.size > kMaxJpegBytes)
            return refuse(str("index entry of frame ", k, " is inconsistent"));
        expected += e.size;
    }
    if (expected != indexOffset)
        return refuse("frames do not end where the index starts");
    proxy->m_width = int(width);
    proxy->m_height = int(height);
    return proxy;
}

ScrubProxy::~ScrubProxy()
{
    if (m_fd >= 0)
        ::close(m_fd);
}

void ScrubProxy::frame(std::int64_t index, cv::Mat& out)
{
    if (index < 0 || index >= frameCount())
        throw InvalidArgument("index", str("proxy frame ", index, " is outside 0..",
                                           frameCount() - 1, " of ", m_file.string()));
    const Entry& e = m_entries[std::size_t(index)];
    m_buffer.resize(e.size);
    if (!readAt(m_fd, e.offset, m_buffer.data(), m_buffer.size()))
        throw FileError(
            m_file, str("frame ", index, ": cannot read ", e.size, " bytes at offset ", e.offset));
    if (fnv1a(std::string_view(reinterpret_cast<const char*>(m_buffer.data()), m_buffer.size())) !=
        e.hash)
        throw FileError(m_file,
                        str("frame ", index, " at offset ", e.offset, ": checksum mismatch"));
    cv::imdecode(m_buffer, cv::IMREAD_COLOR, &out);
    if (out.empty() || out.cols != m_width || out.rows != m_height || out.type() != CV_8UC3)
        throw FileError(m_file, str("frame ", index, " at offset ", e.offset,
                                    ": does not decode to a ", m_width, "x", m_height, " image"));
}

void buildScrubProxy(VideoReader& source, const fs::path& proxyFile,
                     const ScrubProxyOptions& options, Feedback& feedback)
{
    const VideoInfo& info = source.info();
    if (info.isFrameFolder)
        throw InvalidArgument("source",
                              str(source.path().string(), ": a frame folder needs no scrub proxy"));
    if (options.maxWidth < 16 || options.maxHeight < 16 || options.jpegQuality < 1 ||
        options.jpegQuality > 100)
        throw InvalidArgument("options",
                              "scrub proxy: maxWidth/maxHeight must be >= 16, quality 1..100");
    const double scale = std::min(
        {1.0, double(options.maxWidth) / info.width, double(options.maxHeight) / info.height});
    const cv::Size size(std::max(1, int(std::lround(info.width * scale))),
                        std::max(1, int(std::lround(info.height * scale))));
    const std::uint64_t frames = std::uint64_t(info.frameCount);
    if (frames > kMaxFrames)
        throw InvalidArgument("source", str(source.path().string(), ": ", frames,
                                            " frames are more than a scrub proxy holds"));

    std::error_code ec;
    const std::uint64_t sourceSize = fs::file_size(source.path(), ec);
    if (ec)
        throw FileError(source.path(), "cannot read its size: " + ec.message());
    const std::int64_t sourceMtime = detail::modificationNs(source.path());
    fs::create_directories(proxyFile.parent_path(), ec);
    if (ec)
        throw FileError(proxyFile.parent_path(), "cannot create the folder: " + ec.message());

    feedback.setStage("scrub proxy");
    AtomicFileWriter writer(proxyFile);
    const std::string head = header(size.width, size.height, frames, sourceSize, sourceMtime);
    std::string pending = head;
    std::string index;
    index.reserve(frames * kEntryBytes);
    std::uint64_t offset = kHeaderBytes;
    const std::vector<int> params{cv::IMWRITE_JPEG_QUALITY, options.jpegQuality};
    cv::Mat frame;
    cv::Mat scaled;
    std::vector<unsigned char> jpeg;
    source.seek(0);
    for (std::uint64_t k = 0; k < frames; ++k) {
        feedback.throwIfCanceled();
        if (!source.readNext(frame))
            throw FileError(source.path(),
                            str("ended at frame ", k, " of ", frames, " while building its proxy"));
        const cv::Mat* picture = &frame;
        if (size != frame.size()) {
            cv::resize(frame, scaled, size, 0, 0, cv::INTER_AREA);
            picture = &scaled;
        }
        if (!cv::imencode(".jpg", *picture, jpeg, params) || jpeg.empty())
            throw FileError(proxyFile, str("cannot encode frame ", k, " as JPEG"));
        const std::string_view bytes(reinterpret_cast<const char*>(jpeg.data()), jpeg.size());
        appendBytes(index, offset);
        appendBytes(index, std::uint64_t(bytes.size()));
        appendBytes(index, fnv1a(bytes));
        offset += bytes.size();
        pending.append(bytes);
        if (pending.size() >= kWriteChunk) {
            writer.write(pending);
            pending.clear();
        }
        feedback.setProgress(double(k + 1), double(frames), "frames");
    }
    std::string footer;
    appendBytes(footer, offset);
    appendBytes(footer, fnv1a(head + index));
    footer.append(kEndMagic, sizeof kEndMagic);
    writer.write(pending);
    writer.write(index);
    writer.write(footer);
    writer.commit();
}

ScrubProxyReport ensureScrubProxy(VideoReader& source, const fs::path& proxyFile,
                                  const ScrubProxyOptions& options, bool force, Feedback& feedback)
{
    ScrubProxyReport report;
    if (source.info().isFrameFolder) {
        report.state = ScrubProxyState::NotNeeded;
        return report;
    }
    const std::int64_t frames = source.info().frameCount;
    const auto valid = [&](std::string* whyNot) {
        if (!ScrubProxy::open(proxyFile, source.path(), frames, whyNot))
            return false;
        std::error_code ec;
        report.frames = frames;
        report.bytes = fs::file_size(proxyFile, ec);
        return true;
    };
    std::string whyNot;
    if (!force && valid(&whyNot))
        return report;
    std::error_code ec;
    fs::create_directories(proxyFile.parent_path(), ec);
    if (ec)
        throw FileError(proxyFile.parent_path(), "cannot create the folder: " + ec.message());
    bool waited = false;
    const BuildLock lock(fs::path(proxyFile) += ".lock", feedback, waited);
    if (waited && valid(nullptr)) {
        report.state = ScrubProxyState::BuiltElsewhere;
        return report;
    }
    report.reason = force ? std::string("rebuild forced") : withoutFile(whyNot, proxyFile);
    const auto start = std::chrono::steady_clock::now();
    buildScrubProxy(source, proxyFile, options, feedback);
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.state = ScrubProxyState::Built;
    report.frames = frames;
    report.bytes = fs::file_size(proxyFile, ec);
    return report;
}

} // namespace hp::core
