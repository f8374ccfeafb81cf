// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/worldgenerator.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/io/csv.h"
#include "core/io/hoa.h"
#include "core/roi/roiregion.h"
#include "core/synth/detectionsimulator.h"
#include "core/synth/groundtruthrecorder.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/video/videowriter.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

namespace fs = std::filesystem;

namespace hp::core {

namespace {

constexpr const char* kMarker = ".handprobe-synth";
constexpr const char* kVideoInfo = "EPIC_100_video_info.csv";
constexpr const char* kStates = "ground_truth/states.csv";
constexpr const char* kManifest = "manifest.json";

/// The folder is ours to fill if it is new, empty, or holds an earlier synth world, whose
/// outputs are removed (anything else in it is left alone).
void prepareOutput(const fs::path& dir)
{
    std::error_code ec;
    if (fs::exists(dir, ec)) {
        if (!fs::is_directory(dir, ec))
            throw FileError(dir, "exists and is not a folder");
        if (!fs::is_empty(dir, ec)) {
            if (!fs::exists(dir / kMarker))
                throw FileError(dir,
                                "is not empty and holds no synthetic world; choose another --out");
            for (const char* name :
                 {kManifest, kVideoInfo, "videos", "hand-objects", "ground_truth"})
                fs::remove_all(dir / name, ec);
        }
    }
    fs::create_directories(dir / "ground_truth" / "roi", ec);
    if (ec)
        throw FileError(dir, "cannot create the output folder: " + ec.message());
    writeFileAtomic(dir / kMarker, "made by handprobe synth; safe to delete with its folder\n");
}

/// "20.0", "20.003337": Python-like float text for the video info CSV.
std::string decimal(double value)
{
    char text[64];
    std::snprintf(text, sizeof text, "%.6f", value);
    std::string s = text;
    while (s.size() > 1 && s.back() == '0' && s[s.size() - 2] != '.')
        s.pop_back();
    return s;
}

/// Writes `image` encoded as `ext` (".png", ".jpg") with the encoder's `params`.
void writeImage(const fs::path& file, const cv::Mat& image, const std::string& ext,
                const std::vector<int>& params)
{
    std::vector<uchar> bytes;
    if (!cv::imencode(ext, image, bytes, params))
        throw FileError(file, "cannot encode the image");
    writeFileAtomic(file,
                    std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void writePng(const fs::path& file, const cv::Mat& mask)
{
    writeImage(file, mask, ".png", {cv::IMWRITE_PNG_COMPRESSION, 3});
}

/// Normalised bounds of the pixels of `mask` equal to 255 (empty box when none).
Box positiveBounds(const cv::Mat& mask, long long& count)
{
    const cv::Mat positive = mask == 255;
    count = cv::countNonZero(positive);
    if (count == 0)
        return {};
    const cv::Rect r = cv::boundingRect(positive);
    return {double(r.x) / mask.cols, double(r.y) / mask.rows, double(r.x + r.width) / mask.cols,
            double(r.y + r.height) / mask.rows};
}

/// ROI ground truth for frames half a second into each second during an interaction: the
/// all-regions mask and one mask per object whose regions show, at `renderer`'s size, and with
/// `still` the frame itself as a JPEG of the quality of EPIC-ROI's (ffmpeg -q:v 2).
void annotateRoi(const Scene& scene, const Renderer& renderer, const SceneFrame& frame,
                 const FrameTruth& truth, const std::string& videoId, const fs::path& gtDir,
                 bool still, RoiExtent extent, GroundTruthRecorder& recorder, int& masks)
{
    const int stride = std::max(1, int(std::lround(scene.fps().value())));
    if (frame.index % stride != stride / 2)
        return;
    if (std::none_of(truth.objects.begin(), truth.objects.end(),
                     [](const ObjectTruth& o) { return o.episode >= 0 && o.visible >= 0.3; }))
        return;
    cv::Mat mask;
    renderer.roiMask(frame, -1, extent, mask);
    RoiFrame roi;
    roi.frame = frame.index;
    positiveBounds(mask, roi.positive);
    if (roi.positive == 0)
        return;
    roi.hands = cv::countNonZero(mask == 128);
    const std::string name = roiFrameName(videoId, frame.index);
    roi.mask = "roi/" + name + ".png";
    writePng(gtDir / roi.mask, mask);
    ++masks;
    if (still) {
        cv::Mat image;
        renderer.render(frame, image);
        roi.image = "roi/" + name + ".jpg";
        writeImage(gtDir / roi.image, image, ".jpg", {cv::IMWRITE_JPEG_QUALITY, 95});
    }
    for (const ObjectTruth& o : truth.objects) {
        renderer.roiMask(frame, o.id, extent, mask);
        TrueRoiRegion region;
        region.object = o.id;
        region.box = positiveBounds(mask, region.pixels);
        if (region.pixels == 0)
            continue;
        addRegionParts(frame.objects[std::size_t(o.id)].shape,
                       !isStationary(scene.objects()[std::size_t(o.id)].category), extent,
                       region.parts);
        region.mask = str("roi/", name, "_o", o.id, ".png");
        writePng(gtDir / region.mask, mask);
        ++masks;
        roi.regions.push_back(std::move(region));
    }
    recorder.addRoiFrame(std::move(roi));
}

struct VideoResult {
    SynthVideoSummary summary;
    std::string stateRows; ///< rows of states.csv
};

/// Generates one video: frames, detections, ground truth. Polls `stop` once per frame and
/// counts frames into `done`.
VideoResult generateVideo(const SynthConfig& config, int participant, int video,
                          const fs::path& outDir, const std::atomic<bool>& stop,
                          std::atomic<std::int64_t>& done)
{
    const std::string pid = participantId(participant);
    const std::string vid = videoId(participant, video);
    VideoResult result;
    SynthVideoSummary& s = result.summary;
    s.videoId = vid;
    s.participantId = pid;
    s.video = str("videos/", pid, "/", vid, ".mp4");
    s.detections = str("hand-objects/", pid, "/", vid, ".pkl");
    s.groundTruth = str("ground_truth/", vid, ".json");
    fs::create_directories(outDir / "videos" / pid);
    fs::create_directories(outDir / "hand-objects" / pid);

    const Scene scene = Scene::make(config, participant, video);
    const Renderer renderer(scene, config.width, config.height);
    std::optional<Renderer> roiRenderer;
    if (config.roiStills())
        roiRenderer.emplace(scene, config.roiWidth, config.roiHeight);
    DetectionSimulator detector(scene, vid,
                                videoStream(config, participant, video).fork("detections"),
                                config.contactDetector);
    GroundTruthRecorder recorder(scene, vid, pid, config.width, config.height, config.roiExtent);
    VideoWriterOptions options;
    options.fpsNumerator = config.fps.numerator;
    options.fpsDenominator = config.fps.denominator;
    options.threads = 1; // videos run in parallel already
    // Flat synthetic pictures compress well even so; the encoder is most of the cost.
    options.preset = "ultrafast";
    VideoWriter writer(outDir / s.video, config.width, config.height, options);

    std::vector<FrameDetections> detections;
    detections.reserve(std::size_t(scene.frameCount()));
    cv::Mat image;
    const fs::path gtDir = outDir / "ground_truth";
    for (int i = 0; i < scene.frameCount(); ++i) {
        if (stop.load(std::memory_order_relaxed))
            throw CanceledError();
        const SceneFrame frame = scene.frame(i);
        const FrameTruth truth = scene.truth(frame);
        renderer.render(frame, image);
        writer.write(image);
        FrameDetections d = detector.next(frame, truth);
        s.handDetections += std::int64_t(d.hands.size());
        s.objectDetections += std::int64_t(d.objects.size());
        s.framesWithDetections += (d.hands.empty() && d.objects.empty()) ? 0 : 1;
        detections.push_back(std::move(d));
        recorder.add(truth);
        annotateRoi(scene, roiRenderer ? *roiRenderer : renderer, frame, truth, vid, gtDir,
                    config.roiStills(), config.roiExtent, recorder, s.roiMasks);
        done.fetch_add(1, std::memory_order_relaxed);
    }
    writer.finish();
    writeHoaPickle(outDir / s.detections, detections);
    writeFileAtomic(outDir / s.groundTruth, recorder.json());

    s.frames = scene.frameCount();
    s.trueHandBoxes = recorder.handBoxes();
    s.trueObjectBoxes = recorder.objectBoxes();
    s.objects = int(scene.objects().size());
    s.episodes = int(scene.script().episodes.size());
    s.trueObjectTracks = int(recorder.objectTracks().size());
    s.trueHandTracks = int(recorder.handTracks().size());
    s.roiFrames = int(recorder.roiFrames().size());
    s.stateLabels = int(recorder.stateLabels().size());
    for (const StateLabel& l : recorder.stateLabels()) {
        const Box& b = l.box;
        result.stateRows +=
            str(vid, ",", pid, ",", l.frame, ",", l.frame + 1, ",", l.object, ",",
                csvQuote(categoryName(scene.objects()[std::size_t(l.object)].category)), ",",
                csvQuote(join(l.states, ",")), ",", roundGt(b.left), ",", roundGt(b.top), ",",
                roundGt(b.right), ",", roundGt(b.bottom), "\n");
    }
    return result;
}

std::string manifestJson(const SynthConfig& config, const std::vector<SynthVideoSummary>& videos)
{
    nlohmann::json m;
    m["generator"] = "handprobe synth";
    m["format_version"] = 1;
    m["seed"] = config.seed;
    m["participants"] = config.participants;
    m["videos_per_participant"] = config.videosPerParticipant;
    m["seconds"] = config.seconds;
    m["fps"] = config.fps.value();
    m["fps_label"] = config.fps.label();
    m["fps_fraction"] = {config.fps.numerator, config.fps.denominator};
    m["size"] = str(config.width, "x", config.height);
    m["width"] = config.width;
    m["height"] = config.height;
    if (config.contactDetector) // only when on: default manifests stay byte-identical
        m["contact_detector"] = true;
    if (config.roiStills())
        m["roi_size"] = str(config.roiWidth, "x", config.roiHeight);
    if (config.roiExtent != RoiExtent::Parts) // absent by default: default worlds stay the same
        m["roi_regions"] = roiExtentName(config.roiExtent);
    std::int64_t frames = 0, hands = 0, objects = 0, withDetections = 0, trueHands = 0,
                 trueObjects = 0, sceneObjects = 0, episodes = 0, tracks = 0, handTracks = 0,
                 roiFrames = 0, roiMasks = 0, labels = 0;
    nlohmann::json list = nlohmann::json::array();
    for (const SynthVideoSummary& v : videos) {
        frames += v.frames;
        hands += v.handDetections;
        objects += v.objectDetections;
        withDetections += v.framesWithDetections;
        trueHands += v.trueHandBoxes;
        trueObjects += v.trueObjectBoxes;
        sceneObjects += v.objects;
        episodes += v.episodes;
        tracks += v.trueObjectTracks;
        handTracks += v.trueHandTracks;
        roiFrames += v.roiFrames;
        roiMasks += v.roiMasks;
        labels += v.stateLabels;
        list.push_back({{"video_id", v.videoId},
                        {"participant_id", v.participantId},
                        {"frames", v.frames},
                        {"video", v.video},
                        {"detections", v.detections},
                        {"ground_truth", v.groundTruth},
                        {"hand_detections", v.handDetections},
                        {"object_detections", v.objectDetections},
                        {"frames_with_detections", v.framesWithDetections},
                        {"true_hand_boxes", v.trueHandBoxes},
                        {"true_object_boxes", v.trueObjectBoxes},
                        {"objects", v.objects},
                        {"episodes", v.episodes},
                        {"true_tracks", v.trueObjectTracks},
                        {"true_hand_tracks", v.trueHandTracks},
                        {"roi_frames", v.roiFrames},
                        {"roi_masks", v.roiMasks},
                        {"state_labels", v.stateLabels}});
    }
    m["videos"] = videos.size();
    m["frames"] = frames;
    m["detection_frames"] = frames;
    m["frames_with_detections"] = withDetections;
    m["detections"] = hands + objects;
    m["hand_detections"] = hands;
    m["object_detections"] = objects;
    m["true_hand_boxes"] = trueHands;
    m["true_object_boxes"] = trueObjects;
    m["objects"] = sceneObjects;
    m["episodes"] = episodes;
    m["true_tracks"] = tracks;
    m["true_hand_tracks"] = handTracks;
    m["roi_frames"] = roiFrames;
    m["roi_masks"] = roiMasks;
    m["state_labels"] = labels;
    m["files"] = {{"video_info", kVideoInfo}, {"states", kStates}};
    m["per_video"] = list;
    return m.dump(2) + "\n";
}

} // namespace

std::int64_t SynthSummary::frames() const noexcept
{
    std::int64_t n = 0;
    for (const SynthVideoSummary& v : videos)
        n += v.frames;
    return n;
}

std::int64_t SynthSummary::trueObjectTracks() const noexcept
{
    std::int64_t n = 0;
    for (const SynthVideoSummary& v : videos)
        n += v.trueObjectTracks;
    return n;
}

SynthSummary generateWorld(const SynthConfig& config, const fs::path& outDir, Feedback& feedback)
{
    config.validate();
    feedback.setStage("synthesising videos");
    prepareOutput(outDir);

    const int count = config.videoCount();
    const std::int64_t totalFrames = std::int64_t(count) * config.framesPerVideo();
    std::vector<VideoResult> results(static_cast<std::size_t>(count));
    std::atomic<int> nextVideo{0};
    std::atomic<std::int64_t> done{0};
    std::atomic<bool> stop{false};
    std::exception_ptr failure;
    std::mutex failureMutex;
    const auto work = [&] {
        while (!stop.load()) {
            const int i = nextVideo.fetch_add(1);
            if (i >= count)
                return;
            try {
                results[std::size_t(i)] =
                    generateVideo(config, i / config.videosPerParticipant,
                                  i % config.videosPerParticipant, outDir, stop, done);
            } catch (...) {
                const std::lock_guard lock(failureMutex);
                if (!failure)
                    failure = std::current_exception();
                stop = true;
            }
        }
    };
    const int threads = std::clamp(int(std::thread::hardware_concurrency()), 1, std::min(2, count));
    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t)
        workers.emplace_back(work);
    // Progress and cancellation stay on the calling thread (Feedback's contract).
    while (true) {
        const std::int64_t d = done.load();
        feedback.setProgress(double(d), double(totalFrames), "frames");
        if (feedback.isCanceled())
            stop = true;
        if (stop.load() || d >= totalFrames)
            break;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    for (std::thread& w : workers)
        w.join();
    if (failure && !feedback.isCanceled())
        std::rethrow_exception(failure);
    feedback.throwIfCanceled();

    SynthSummary summary;
    summary.config = config;
    std::string info = "video_id,duration,fps,resolution\n";
    std::string states =
        "video_id,participant_id,frame,frame_number,object_id,object,state,left,top,"
        "right,bottom\n";
    for (VideoResult& r : results) {
        const SynthVideoSummary& v = r.summary;
        info += str(v.videoId, ",", decimal(v.frames / config.fps.value()), ",",
                    config.fps.csvText(), ",", config.width, "x", config.height, "\n");
        states += r.stateRows;
        summary.videos.push_back(v);
    }
    writeFileAtomic(outDir / kVideoInfo, info);
    writeFileAtomic(outDir / kStates, states);
    summary.manifest = manifestJson(config, summary.videos);
    writeFileAtomic(outDir / kManifest, summary.manifest);
    feedback.setProgress(double(totalFrames), double(totalFrames), "frames");
    return summary;
}

} // namespace hp::core
