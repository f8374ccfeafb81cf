// SPDX-License-Identifier: GPL-3.0-or-later
// bench_video [--out DIR] [--seeks N] [--json FILE] [--quick]
//
// Generates test videos once (TestPattern frames: frame number drawn in, fast panning noise;
// 59.94 fps, B-frames, short and long GOPs) in DIR (default /tmp/handprobe-bench-video), then
// compares VideoReader with OpenCV's cv::VideoCapture (FFmpeg backend) on each file:
//   * sequential decode: VideoReader::readNext vs VideoCapture::read, fps and CPU per frame;
//   * random access to N random frames (default 200): VideoReader::frame vs
//     VideoCapture::set(CAP_PROP_POS_FRAMES) + read; latency median / p95 / max, wall and
//     process CPU time (all decoder threads);
//   * scrubbing around the last frame: 30 steps back and 30 forward after showing it;
//   * correctness: every frame each reader returns against the number drawn into it, and our
//     random frames against our own sequential decode, pixel-exact (64-bit hash).
// The readers take turns (per seek, per 100-frame chunk), so load from other processes hits
// them alike; CPU times are the robust numbers on a busy machine.
// Prints one table; exit status 1 when a correctness check fails.
#include "core/video/testpattern.h"
#include "core/video/videoreader.h"
#include "core/video/videowriter.h"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

namespace fs = std::filesystem;
using hp::core::TestPattern;
using hp::core::VideoOpenOptions;
using hp::core::VideoReader;
using hp::core::VideoWriter;
using hp::core::VideoWriterOptions;

namespace {

using Clock = std::chrono::steady_clock;

struct Spec {
    const char* name;
    int width;
    int height;
    int frames;
    int gop;
    int bFrames;
};

// 59.94 fps like EPIC-KITCHENS; the long-GOP files are the hard case for seeking.
const Spec kSpecs[] = {
    {"epic456_gop32", 456, 256, 1200, 32, 2},
    {"epic456_gop300", 456, 256, 1200, 300, 3},
    {"hd1080_gop60", 1920, 1080, 600, 60, 2},
    {"hd1080_gop250", 1920, 1080, 600, 250, 3},
};

constexpr int kChunk = 100; ///< sequential frames per turn

double cpuSeconds()
{
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

/// Wall and CPU milliseconds of one call.
template <typename F>
std::pair<double, double> timed(F&& f)
{
    const double c0 = cpuSeconds();
    const auto t0 = Clock::now();
    f();
    return {std::chrono::duration<double, std::milli>(Clock::now() - t0).count(),
            (cpuSeconds() - c0) * 1000};
}

std::uint64_t hashPixels(const cv::Mat& m)
{
    std::uint64_t h = 14695981039346656037ull;
    for (int y = 0; y < m.rows; ++y) {
        const std::uint8_t* row = m.ptr<std::uint8_t>(y);
        const std::size_t n = std::size_t(m.cols) * m.elemSize();
        for (std::size_t i = 0; i < n; ++i)
            h = (h ^ row[i]) * 1099511628211ull;
    }
    return h;
}

struct Latency {
    double median = 0;
    double p95 = 0;
    double max = 0;
};

Latency summarize(std::vector<double> ms)
{
    Latency l;
    if (ms.empty())
        return l;
    std::sort(ms.begin(), ms.end());
    l.median = ms[ms.size() / 2];
    l.p95 = ms[std::min(ms.size() - 1, std::size_t(double(ms.size()) * 0.95))];
    l.max = ms.back();
    return l;
}

/// One reader under test.
class Subject {
public:
    virtual ~Subject() = default;
    virtual const char* name() const = 0;
    virtual void rewind() = 0;
    virtual bool next(cv::Mat& frame) = 0;
    virtual bool at(std::int64_t index, cv::Mat& frame) = 0;
    virtual bool isOurs() const = 0;
};

class OpenCvSubject final : public Subject {
public:
    explicit OpenCvSubject(const fs::path& file)
        : m_file(file)
    {
        rewind();
    }
    const char* name() const override { return "opencv"; }
    void rewind() override { m_capture.open(m_file.string(), cv::CAP_FFMPEG); }
    bool next(cv::Mat& frame) override { return m_capture.read(frame); }
    bool at(std::int64_t index, cv::Mat& frame) override
    {
        m_capture.set(cv::CAP_PROP_POS_FRAMES, double(index));
        return m_capture.read(frame);
    }
    bool isOurs() const override { return false; }

private:
    fs::path m_file;
    cv::VideoCapture m_capture;
};

class OurSubject final : public Subject {
public:
    OurSubject(const fs::path& file, const char* name, const VideoOpenOptions& options)
        : m_name(name)
        , m_reader(VideoReader::open(file, options))
    {
    }
    const char* name() const override { return m_name; }
    void rewind() override { m_reader->seek(0); }
    bool next(cv::Mat& frame) override { return m_reader->readNext(frame); }
    bool at(std::int64_t index, cv::Mat& frame) override
    {
        m_reader->frame(index, frame);
        return true;
    }
    bool isOurs() const override { return true; }

private:
    const char* m_name;
    std::unique_ptr<VideoReader> m_reader;
};

struct Result {
    double seqFps = 0;
    double seqCpuMs = 0;
    std::int64_t seqFrames = 0;
    std::int64_t seqWrong = 0;
    Latency seek;
    Latency seekCpu;
    std::int64_t seekWrong = 0;
    std::int64_t seekNotSequential = 0;
    Latency scrub;
};

/// Sequential decode of the whole file by every subject, in turns of kChunk frames.
void measureSequential(std::vector<Subject*> subjects, std::vector<Result*> results)
{
    std::vector<double> wall(subjects.size()), cpu(subjects.size());
    std::vector<bool> done(subjects.size());
    std::vector<cv::Mat> frames(subjects.size());
    for (bool any = true; any;) {
        any = false;
        for (std::size_t s = 0; s < subjects.size(); ++s) {
            if (done[s])
                continue;
            any = true;
            const auto [w, c] = timed([&] {
                for (int i = 0; i < kChunk; ++i) {
                    if (!subjects[s]->next(frames[s])) {
                        done[s] = true;
                        break;
                    }
                    ++results[s]->seqFrames;
                }
            });
            wall[s] += w;
            cpu[s] += c;
        }
    }
    for (std::size_t s = 0; s < subjects.size(); ++s) {
        const double n = double(std::max<std::int64_t>(1, results[s]->seqFrames));
        results[s]->seqFps = n / (wall[s] / 1000);
        results[s]->seqCpuMs = cpu[s] / n;
    }
}

/// Untimed: every frame shows its own number.
void checkSequential(Subject& subject, const TestPattern& pattern, Result& result)
{
    subject.rewind();
    cv::Mat frame;
    for (std::int64_t k = 0; subject.next(frame); ++k)
        result.seqWrong += pattern.readNumber(frame) != k;
}

using Hashes = std::unordered_map<std::int64_t, std::uint64_t>;

/// Our sequential decode's hashes of `targets`: what random access must reproduce exactly.
Hashes sequentialHashes(const fs::path& file, const std::vector<std::int64_t>& targets)
{
    Hashes hashes;
    for (const std::int64_t k : targets)
        hashes[k] = 0;
    const auto reader = VideoReader::open(file);
    cv::Mat frame;
    for (std::int64_t k = 0; reader->readNext(frame); ++k)
        if (const auto it = hashes.find(k); it != hashes.end())
            it->second = hashPixels(frame);
    return hashes;
}

/// Random access by every subject, taking turns per target.
void measureSeeks(std::vector<Subject*> subjects, std::vector<Result*> results,
                  const std::vector<std::int64_t>& targets, const TestPattern& pattern,
                  const Hashes& expected)
{
    std::vector<std::vector<double>> wall(subjects.size()), cpu(subjects.size());
    cv::Mat frame;
    for (const std::int64_t k : targets) {
        for (std::size_t s = 0; s < subjects.size(); ++s) {
            bool ok = false;
            const auto [w, c] = timed([&] { ok = subjects[s]->at(k, frame); });
            wall[s].push_back(w);
            cpu[s].push_back(c);
            results[s]->seekWrong += !ok || pattern.readNumber(frame) != k;
            if (subjects[s]->isOurs())
                results[s]->seekNotSequential += hashPixels(frame) != expected.at(k);
        }
    }
    for (std::size_t s = 0; s < subjects.size(); ++s) {
        results[s]->seek = summarize(wall[s]);
        results[s]->seekCpu = summarize(cpu[s]);
    }
}

/// Shows the last frame, then steps 30 frames back and 30 forward again.
void measureScrub(std::vector<Subject*> subjects, std::vector<Result*> results, std::int64_t frames)
{
    std::vector<std::int64_t> steps;
    for (std::int64_t k = frames - 2; k >= std::max<std::int64_t>(0, frames - 31); --k)
        steps.push_back(k);
    for (std::int64_t k = std::max<std::int64_t>(0, frames - 30); k < frames; ++k)
        steps.push_back(k);
    std::vector<std::vector<double>> wall(subjects.size());
    cv::Mat frame;
    for (Subject* subject : subjects)
        subject->at(frames - 1, frame);
    for (const std::int64_t k : steps)
        for (std::size_t s = 0; s < subjects.size(); ++s)
            wall[s].push_back(timed([&] { subjects[s]->at(k, frame); }).first);
    for (std::size_t s = 0; s < subjects.size(); ++s)
        results[s]->scrub = summarize(wall[s]);
}

fs::path ensureVideo(const fs::path& dir, const Spec& spec)
{
    const fs::path file = dir / (std::string(spec.name) + ".mp4");
    if (fs::exists(file))
        return file;
    std::fprintf(stderr, "generating %s (%dx%d, %d frames, GOP %d, %d B-frames)...\n", file.c_str(),
                 spec.width, spec.height, spec.frames, spec.gop, spec.bFrames);
    VideoWriterOptions options;
    options.fpsNumerator = 60000;
    options.fpsDenominator = 1001;
    options.gopSize = spec.gop;
    options.maxBFrames = spec.bFrames;
    options.quality = 23;
    const TestPattern pattern(spec.width, spec.height);
    VideoWriter writer(file, spec.width, spec.height, options);
    for (int k = 0; k < spec.frames; ++k)
        writer.write(pattern.frame(k));
    writer.finish();
    return file;
}

const char* verdict(bool ok)
{
    return ok ? "met" : "MISSED";
}

} // namespace

int main(int argc, char** argv)
{
    fs::path dir = "/tmp/handprobe-bench-video";
    int seekCount = 200;
    std::string jsonFile;
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--out" && i + 1 < argc) {
            dir = argv[++i];
        } else if (arg == "--seeks" && i + 1 < argc) {
            seekCount = std::max(1, std::atoi(argv[++i]));
        } else if (arg == "--json" && i + 1 < argc) {
            jsonFile = argv[++i];
        } else if (arg == "--quick") {
            quick = true;
        } else {
            std::fprintf(stderr, "usage: bench_video [--out DIR] [--seeks N] [--json FILE] "
                                 "[--quick]   (--quick: the 456x256 files only)\n");
            return 2;
        }
    }
    fs::create_directories(dir);
    std::string json = "[\n";
    bool allCorrect = true;
    bool allTargets = true;
    std::printf("%-15s %-22s %8s %7s | %8s %8s %8s | %7s %7s | %7s | %s\n", "video", "reader",
                "seq fps", "cpu ms", "seek med", "seek p95", "seek max", "cpu med", "cpu p95",
                "scrub", "wrong frames (seq, seek)");
    for (const Spec& spec : kSpecs) {
        if (quick && spec.width > 1000)
            continue;
        const fs::path file = ensureVideo(dir, spec);
        const TestPattern pattern(spec.width, spec.height);

        const auto [indexMs, indexCpu] = timed([&] { VideoReader::open(file); });
        const std::int64_t frames = VideoReader::open(file)->info().frameCount;
        std::mt19937_64 rng(42);
        std::uniform_int_distribution<std::int64_t> pick(0, frames - 1);
        std::vector<std::int64_t> targets(static_cast<std::size_t>(seekCount));
        for (auto& t : targets)
            t = pick(rng);
        const Hashes expected = sequentialHashes(file, targets);

        // Defaults: frame-threaded sequential decoding, single-threaded random access, 64
        // decoded frames cached. The variants show what each choice is worth.
        VideoOpenOptions cold;
        cold.decodedCacheFrames = 0; // every random access decodes from a keyframe
        VideoOpenOptions coldThreaded = cold;
        coldThreaded.seekDecoderThreads = 0;
        VideoOpenOptions oneThread;
        oneThread.decoderThreads = 1;
        OpenCvSubject opencv(file);
        OurSubject ours(file, "videoreader", VideoOpenOptions{});
        OurSubject oursCold(file, "videoreader cache off", cold);
        OurSubject oursThreaded(file, "  + frame-thread seeks", coldThreaded);
        OurSubject oursOne(file, "videoreader 1 thread", oneThread);
        std::vector<Subject*> all = {&opencv, &ours, &oursCold, &oursThreaded, &oursOne};
        std::vector<Result> results(all.size());
        std::vector<Result*> r;
        for (Result& x : results)
            r.push_back(&x);

        measureSequential({&opencv, &ours, &oursOne}, {r[0], r[1], r[4]});
        for (std::size_t s : {0, 1, 4})
            checkSequential(*all[s], pattern, results[s]);
        measureSeeks({&opencv, &ours, &oursCold, &oursThreaded}, {r[0], r[1], r[2], r[3]}, targets,
                     pattern, expected);
        measureScrub({&opencv, &ours}, {r[0], r[1]}, frames);

        for (std::size_t s = 0; s < all.size(); ++s) {
            const Result& x = results[s];
            if (s == 4) { // sequential only
                std::printf("%-15s %-22s %8.1f %7.2f |\n", spec.name, all[s]->name(), x.seqFps,
                            x.seqCpuMs);
                continue;
            }
            char seq[64] = "       -       -";
            if (x.seqFrames > 0)
                std::snprintf(seq, sizeof seq, "%8.1f %7.2f", x.seqFps, x.seqCpuMs);
            std::printf("%-15s %-22s %s | %8.2f %8.2f %8.2f | %7.2f %7.2f | %7.3f | %lld, %lld%s\n",
                        spec.name, all[s]->name(), seq, x.seek.median, x.seek.p95, x.seek.max,
                        x.seekCpu.median, x.seekCpu.p95, x.scrub.median,
                        static_cast<long long>(x.seqWrong), static_cast<long long>(x.seekWrong),
                        x.seekNotSequential ? "  NOT EQUAL TO SEQUENTIAL" : "");
        }
        const Result& cv = results[0];
        const Result& we = results[1];
        const bool seekTarget = we.seek.p95 <= 0.5 * cv.seek.p95;
        const bool seqTarget = we.seqFps >= cv.seqFps;
        std::printf("%-15s index %.0f ms; seek p95 %.2fx opencv (cpu %.2fx, cache off %.2fx): "
                    "%s; seq fps %.2fx opencv (cpu/frame %.2fx): %s\n",
                    spec.name, indexMs, we.seek.p95 / cv.seek.p95, we.seekCpu.p95 / cv.seekCpu.p95,
                    results[2].seek.p95 / cv.seek.p95, verdict(seekTarget), we.seqFps / cv.seqFps,
                    we.seqCpuMs / cv.seqCpuMs, verdict(seqTarget));
        std::fflush(stdout);
        bool correct = we.seqFrames == spec.frames;
        for (std::size_t s : {1, 2, 3, 4})
            correct = correct && results[s].seqWrong == 0 && results[s].seekWrong == 0 &&
                      results[s].seekNotSequential == 0;
        allCorrect = allCorrect && correct;
        allTargets = allTargets && seekTarget && seqTarget;

        char entry[1536];
        std::snprintf(
            entry, sizeof entry,
            "  {\"video\": \"%s\", \"width\": %d, \"height\": %d, \"frames\": %lld, \"gop\": %d, "
            "\"index_ms\": %.1f, \"seq_fps\": {\"ours\": %.1f, \"ours_1thread\": %.1f, "
            "\"opencv\": %.1f}, \"seq_cpu_ms\": {\"ours\": %.3f, \"opencv\": %.3f}, "
            "\"seek_median_ms\": {\"ours\": %.2f, \"ours_cold\": %.2f, \"opencv\": %.2f}, "
            "\"seek_p95_ms\": {\"ours\": %.2f, \"ours_cold\": %.2f, \"ours_cold_threaded\": %.2f, "
            "\"opencv\": %.2f}, \"seek_cpu_p95_ms\": {\"ours\": %.2f, \"ours_cold\": %.2f, "
            "\"opencv\": %.2f}, \"scrub_median_ms\": {\"ours\": %.3f, \"opencv\": %.2f}, "
            "\"opencv_wrong_frames\": %lld, \"correct\": %s}",
            spec.name, spec.width, spec.height, static_cast<long long>(frames), spec.gop, indexMs,
            we.seqFps, results[4].seqFps, cv.seqFps, we.seqCpuMs, cv.seqCpuMs, we.seek.median,
            results[2].seek.median, cv.seek.median, we.seek.p95, results[2].seek.p95,
            results[3].seek.p95, cv.seek.p95, we.seekCpu.p95, results[2].seekCpu.p95,
            cv.seekCpu.p95, we.scrub.median, cv.scrub.median,
            static_cast<long long>(cv.seqWrong + cv.seekWrong), correct ? "true" : "false");
        if (json.size() > 2)
            json += ",\n";
        json += entry;
    }
    json += "\n]\n";
    if (!jsonFile.empty())
        std::ofstream(jsonFile) << json;
    std::printf("correctness: %s; targets (seek p95 <= 0.5x opencv, seq fps >= 1x opencv): %s\n",
                allCorrect ? "all our frames exact" : "FAILED", allTargets ? "met" : "not all met");
    return allCorrect ? 0 : 1;
}
