// SPDX-License-Identifier: GPL-3.0-or-later
// bench_tracks [--videos N] [--frames F] [--seed S] [--python-videos K] [--python EXE]
//              [--no-python] [--repeat R]
// bench_tracks --truth WORLD
// bench_tracks [--repeat R] --crops WORLD
//
// Object-track mining speed (`handprobe mine --kind objects --no-crops`: linking with the
// Hungarian solver, box smoothing, hand association, sampling, segments) on a synthetic set
// of N videos x F detection frames, against bench/tracks/reference_tracks.py, a
// straightforward Python + NumPy/SciPy (`linear_sum_assignment`, `median_filter`)
// implementation of the same algorithm, run side by side on the same detections.
//
// Prints detection frames per CPU second for both (CPU time, so other processes on a busy
// machine distort it less than wall time; wall time is shown too), the ratio, the CPU
// nanoseconds per frame of each C++ stage (linking, hand matching, per-track mining), and the
// work done (tracks, entries, samples), which must agree between the two (exit status 1
// otherwise). The Python side runs on the first K videos (default: all) so a quick run stays
// quick; rates are per frame either way. Peak memory is printed per video count to show it stays
// flat.
//
// --truth WORLD mines every video of a `handprobe synth` world (its HOA pickles) with the
// reference quirks and with them fixed, and prints precision, recall (one-to-one matching at
// spatio-temporal IoU 0.5, core/tracks/truthmatch.h) and the mean length ratio against the
// generator's true tracks.
//
// --crops WORLD mines every video of a synth world with crops (`handprobe mine --kind objects`,
// strips to a temporary folder) and, first, decodes the same video sequentially with nothing
// else (VideoReader::readNext). It prints crops/s, the decode fps of both passes and their
// ratio, wall and CPU per frame (the CPU ratio moves less with the load), per round and for
// each pass's best of R rounds (default 3): the crop pass should cost little more than
// decoding the frames it needs.
#include "core/base/feedback.h"
#include "core/io/hoa.h"
#include "core/tracks/minedtrack.h"
#include "core/tracks/objecttracker.h"
#include "core/tracks/sampling.h"
#include "core/tracks/trackhands.h"
#include "core/tracks/truthmatch.h"
#include "core/tracks/videominer.h"
#include "core/video/videoreader.h"

#include "detectionsynth.h"

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace hp;

namespace {

using Clock = std::chrono::steady_clock;

/// CPU seconds of this process (the miner is single-threaded).
double cpuSeconds()
{
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Work {
    long long frames = 0;
    long long tracks = 0;
    long long entries = 0;
    long long samples = 0;
    /// CPU seconds per stage: linking, hand matching, per-track mining (smoothing, hands,
    /// samples, segments).
    double linkSeconds = 0;
    double matchSeconds = 0;
    double trackSeconds = 0;
};

/// Mines the object tracks of `frames` the way `handprobe mine --kind objects` does.
void mineVideo(const std::vector<core::FrameDetections>& frames, double fps, Work& work)
{
    const double t0 = cpuSeconds();
    std::vector<core::ObjectTrack> tracks = core::linkObjectTracks(frames);
    const double t1 = cpuSeconds();
    const int rate = core::objectSampleRate(fps);
    const core::TrackHandOptions handOptions;
    const core::VideoHandMatches handMatches(frames, handOptions.objectThreshold,
                                             handOptions.handThreshold);
    const double t2 = cpuSeconds();
    work.linkSeconds += t1 - t0;
    work.matchSeconds += t2 - t1;
    for (core::ObjectTrack& t : tracks) {
        work.entries += long(t.entries.size());
        const core::MinedObjectTrack m = core::mineObjectTrack(
            std::move(t), frames, rate, core::Quirks::reference(), &handMatches);
        work.samples += long(m.samples.size());
        ++work.tracks;
    }
    work.trackSeconds += cpuSeconds() - t2;
    work.frames += long(frames.size());
}

long peakRssKiB()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;
}

/// Extracts `"key": number` from the script's one-line JSON.
double jsonNumber(const std::string& text, const std::string& key)
{
    const std::size_t at = text.find("\"" + key + "\":");
    return at == std::string::npos ? -1 : std::atof(text.c_str() + at + key.size() + 3);
}

/// The --truth report over a synth world folder.
int truthReport(const fs::path& world)
{
    struct Mode {
        const char* name;
        core::Quirks quirks;
        core::TruthMatching total;
    };
    Mode modes[] = {{"reference quirks", core::Quirks::reference(), {}},
                    {"--fix-quirks", core::Quirks::fixed(), {}}};
    long long frames = 0;
    std::vector<fs::path> truths;
    for (const fs::directory_entry& e : fs::directory_iterator(world / "ground_truth"))
        if (e.is_regular_file() && e.path().extension() == ".json")
            truths.push_back(e.path());
    std::sort(truths.begin(), truths.end());
    for (const fs::path& truthFile : truths) {
        const std::string video = truthFile.stem().string();
        const fs::path pickle = world / "hand-objects" / video.substr(0, 3) / (video + ".pkl");
        const std::vector<core::FrameDetections> detections = core::readHoaPickle(pickle);
        const std::vector<core::TruthTrack> truth = core::readTruthTracks(truthFile);
        frames += long(detections.size());
        for (Mode& m : modes) {
            core::ObjectTrackerOptions o;
            o.quirks = m.quirks;
            m.total +=
                core::matchTracksToTruth(core::linkObjectTracks(detections, o), detections, truth);
        }
    }
    std::printf("synth world %s: %zu videos, %lld frames\n", world.c_str(), truths.size(), frames);
    for (const Mode& m : modes)
        std::printf("%-17s mined %5lld  true %5lld  matched %5zu  precision %.3f  recall %.3f  "
                    "length ratio %.3f\n",
                    m.name, m.total.minedTracks, m.total.truthTracks, m.total.matches.size(),
                    m.total.precision(), m.total.recall(), m.total.meanLengthRatio());
    return 0;
}

/// One --crops round over a world: both passes over every video.
struct CropRound {
    double decodeSeconds = 0, cropSeconds = 0, decodeCpu = 0, cropCpu = 0;
    long long decodeFrames = 0, cropFrames = 0, crops = 0, strips = 0;

    double decodeFps() const
    {
        return decodeSeconds > 0 ? double(decodeFrames) / decodeSeconds : 0;
    }
    double cropFps() const { return cropSeconds > 0 ? double(cropFrames) / cropSeconds : 0; }
    double decodeCpuMs() const
    {
        return decodeFrames > 0 ? 1e3 * decodeCpu / double(decodeFrames) : 0;
    }
    double cropCpuMs() const { return cropFrames > 0 ? 1e3 * cropCpu / double(cropFrames) : 0; }
};

CropRound cropRound(const fs::path& world, const std::vector<fs::path>& pickles)
{
    const fs::path strips = fs::temp_directory_path() / "handprobe-bench-crops";
    CropRound round;
    for (const fs::path& pickle : pickles) {
        const std::string code = pickle.stem().string();
        const fs::path video = world / "videos" / code.substr(0, 3) / (code + ".mp4");
        fs::remove_all(strips);
        const auto t0 = Clock::now();
        const double c0 = cpuSeconds();
        {
            const auto reader = core::VideoReader::open(video);
            cv::Mat frame;
            while (reader->readNext(frame))
                ++round.decodeFrames;
        }
        round.decodeCpu += cpuSeconds() - c0;
        round.decodeSeconds += std::chrono::duration<double>(Clock::now() - t0).count();

        core::VideoMiningInput in;
        in.code = code;
        {
            const auto reader = core::VideoReader::open(video);
            in.fps = reader->info().fps;
            in.width = reader->info().width;
            in.height = reader->info().height;
            in.videoFrames = reader->info().frameCount;
        }
        in.detections = core::readHoaPickle(pickle);
        in.videoPath = video;
        in.stripDir = strips;
        core::MiningSelection selection;
        selection.hands = selection.acpFrames = false;
        core::Feedback feedback;
        const double c1 = cpuSeconds();
        const core::VideoMiningResult r = core::mineVideo(std::move(in), selection, {}, feedback);
        round.cropCpu += cpuSeconds() - c1;
        round.cropSeconds += r.crops.seconds;
        round.cropFrames += r.crops.framesDecoded;
        round.crops += r.crops.crops;
        round.strips += r.crops.strips;
    }
    fs::remove_all(strips);
    return round;
}

/// The --crops report over a synth world folder: `repeat` rounds, each pass's best of them.
int cropReport(const fs::path& world, int repeat)
{
    std::vector<fs::path> pickles;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(world / "hand-objects"))
        if (e.is_regular_file() && e.path().extension() == ".pkl")
            pickles.push_back(e.path());
    std::sort(pickles.begin(), pickles.end());
    std::printf("synth world %s: %zu videos, %d rounds\n", world.c_str(), pickles.size(), repeat);
    CropRound best;
    std::vector<double> wallRatios, cpuRatios;
    for (int r = 0; r < repeat; ++r) {
        const CropRound round = cropRound(world, pickles);
        wallRatios.push_back(round.decodeFps() / round.cropFps());
        cpuRatios.push_back(round.cropCpuMs() / round.decodeCpuMs());
        std::printf("round %d: decode %5.0f frames/s, crop pass %5.0f frames/s (%.2fx); CPU per "
                    "frame %.3f / %.3f ms (%.2fx)\n",
                    r + 1, round.decodeFps(), round.cropFps(), round.decodeFps() / round.cropFps(),
                    round.decodeCpuMs(), round.cropCpuMs(),
                    round.cropCpuMs() / round.decodeCpuMs());
        if (r == 0) {
            best = round;
            continue;
        }
        if (round.decodeSeconds < best.decodeSeconds) {
            best.decodeSeconds = round.decodeSeconds;
            best.decodeCpu = round.decodeCpu;
        }
        if (round.cropSeconds < best.cropSeconds) {
            best.cropSeconds = round.cropSeconds;
            best.cropCpu = round.cropCpu;
        }
    }
    std::printf("best of %d rounds:\n", repeat);
    std::printf("sequential decode  %8.0f frames/s  (%lld frames, %.2f s wall, %.2f CPU s)\n",
                best.decodeFps(), best.decodeFrames, best.decodeSeconds, best.decodeCpu);
    std::printf("crop pass          %8.0f frames/s  (%lld frames, %.2f s wall, %.2f CPU s)  %lld "
                "crops in %lld strips, %.0f crops/s\n",
                best.cropFps(), best.cropFrames, best.cropSeconds, best.cropCpu, best.crops,
                best.strips, best.cropSeconds > 0 ? double(best.crops) / best.cropSeconds : 0);
    std::printf("crop pass / decode time per frame: %.2fx (CPU per frame %.3f / %.3f ms: %.2fx)\n",
                best.cropFps() > 0 ? best.decodeFps() / best.cropFps() : 0, best.cropCpuMs(),
                best.decodeCpuMs(), best.cropCpuMs() / best.decodeCpuMs());
    // The passes of one round ran next to each other, so their ratio shares the load of the
    // moment; the best rounds of the two passes may not.
    const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
    };
    std::printf("median of the rounds' ratios: %.2fx wall, %.2fx CPU\n", median(wallRatios),
                median(cpuRatios));
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    int videos = 100, frames = 1500, pythonVideos = -1, repeat = 3;
    std::uint64_t seed = 1;
    std::string python = "/usr/bin/python3";
    bool runPython = true;
    std::string cropsWorld;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> const char* {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "%s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--videos")
            videos = std::atoi(next());
        else if (a == "--frames")
            frames = std::atoi(next());
        else if (a == "--seed")
            seed = std::strtoull(next(), nullptr, 10);
        else if (a == "--python-videos")
            pythonVideos = std::atoi(next());
        else if (a == "--python")
            python = next();
        else if (a == "--no-python")
            runPython = false;
        else if (a == "--repeat")
            repeat = std::max(1, std::atoi(next()));
        else if (a == "--truth")
            return truthReport(next());
        else if (a == "--crops")
            cropsWorld = next();
        else {
            std::fprintf(stderr, "usage: bench_tracks [--videos N] [--frames F] [--seed S] "
                                 "[--python-videos K] [--python EXE] [--no-python] "
                                 "[--repeat R] | --truth WORLD | [--repeat R] --crops WORLD\n");
            return 2;
        }
    }
    if (!cropsWorld.empty())
        return cropReport(cropsWorld, repeat);
    if (pythonVideos < 0 || pythonVideos > videos)
        pythonVideos = videos;

    // Alternate EPIC's two common frame rates (sample rate 6 and 5). Videos are generated
    // one at a time and dropped after mining, so peak memory shows what mining needs.
    auto makeVideo = [&](int v) {
        bench::DetectionSynthOptions o;
        o.frames = frames;
        o.fps = v % 3 == 2 ? 50.0 : 59.94;
        o.seed = seed * 1000003 + std::uint64_t(v);
        return bench::SynthVideo{"B" + std::to_string(v), o.fps, 456, 256,
                                 bench::synthesizeDetections(o)};
    };

    // C++: the CPU time of mining only (not generating), best of `repeat` passes.
    double best = 1e300, bestWall = 1e300;
    Work cpp, cppSubset, stages; // stages: the best pass
    std::vector<long> rssAt;
    for (int r = 0; r < repeat; ++r) {
        Work w, subset;
        double cpu = 0, wall = 0;
        for (int v = 0; v < videos; ++v) {
            const bench::SynthVideo video = makeVideo(v);
            const auto t0 = Clock::now();
            const double c0 = cpuSeconds();
            mineVideo(video.frames, video.fps, w);
            cpu += cpuSeconds() - c0;
            wall += std::chrono::duration<double>(Clock::now() - t0).count();
            if (v + 1 == pythonVideos)
                subset = w;
            if (r == 0 && (v + 1 == 1 || v + 1 == videos / 2 || v + 1 == videos))
                rssAt.push_back(peakRssKiB());
        }
        if (cpu < best) {
            best = cpu;
            stages = w;
        }
        bestWall = std::min(bestWall, wall);
        cpp = w;
        cppSubset = subset;
    }
    const double cppRate = double(cpp.frames) / best;
    std::printf("synthetic set: %d videos x %d detection frames (%lld frames)\n", videos, frames,
                cpp.frames);
    std::printf("C++      %12.0f frames/CPU-s  (%.3f CPU s, %.3f s wall, best of %d)  tracks %lld  "
                "entries %lld  samples %lld\n",
                cppRate, best, bestWall, repeat, cpp.tracks, cpp.entries, cpp.samples);
    auto nsPerFrame = [&](double seconds) { return 1e9 * seconds / double(cpp.frames); };
    std::printf("per frame (best pass): linking %.0f ns, hand matching %.0f ns, track mining %.0f "
                "ns (smoothing, hands, samples, segments)\n",
                nsPerFrame(stages.linkSeconds), nsPerFrame(stages.matchSeconds),
                nsPerFrame(stages.trackSeconds));
    std::printf("peak RSS: %ld / %ld / %ld KiB after 1 / %d / %d videos mined\n",
                rssAt.empty() ? 0 : rssAt[0], rssAt.size() > 1 ? rssAt[1] : 0,
                rssAt.size() > 2 ? rssAt[2] : 0, videos / 2, videos);
    if (!runPython)
        return 0;

    const fs::path dir = fs::temp_directory_path() / "handprobe-bench-tracks";
    fs::create_directories(dir);
    const fs::path input = dir / "detections.json";
    {
        std::FILE* f = std::fopen(input.c_str(), "w");
        if (!f) {
            std::fprintf(stderr, "%s: cannot write\n", input.c_str());
            return 1;
        }
        std::fputs("{\"videos\": [", f);
        for (int v = 0; v < pythonVideos; ++v)
            bench::writeReferenceVideo(f, makeVideo(v), v == 0);
        std::fputs("]}\n", f);
        std::fclose(f);
    }
    const std::string command =
        python + " " + HP_REFERENCE_SCRIPT + " " + input.string() + " --kind objects --time";
    std::FILE* pipe = popen(command.c_str(), "r");
    std::string out;
    char buffer[4096];
    while (pipe && std::fgets(buffer, sizeof buffer, pipe))
        out += buffer;
    if (!pipe || pclose(pipe) != 0 || out.empty()) {
        std::fprintf(stderr, "python reference failed: %s\n", command.c_str());
        return 1;
    }
    const double pyRate = jsonNumber(out, "frames_per_cpu_second");
    const long long pyTracks = (long long)jsonNumber(out, "tracks");
    const long long pyEntries = (long long)jsonNumber(out, "entries");
    const long long pySamples = (long long)jsonNumber(out, "samples");
    std::printf(
        "Python   %12.0f frames/CPU-s  (%.3f CPU s, %.3f s wall on %d videos)  tracks %lld  "
        "entries %lld  samples %lld\n",
        pyRate, jsonNumber(out, "cpu_seconds"), jsonNumber(out, "seconds"), pythonVideos, pyTracks,
        pyEntries, pySamples);
    std::printf("speed-up %12.1fx\n", cppRate / pyRate);
    if (pyTracks != cppSubset.tracks || pyEntries != cppSubset.entries ||
        pySamples != cppSubset.samples) {
        std::fprintf(stderr,
                     "MISMATCH: C++ on the same %d videos: tracks %lld entries %lld "
                     "samples %lld\n",
                     pythonVideos, cppSubset.tracks, cppSubset.entries, cppSubset.samples);
        return 1;
    }
    std::printf("work agrees with the Python reference on %d videos\n", pythonVideos);
    return 0;
}
