// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/graspclassifier.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/eval/averageprecision.h"
#include "core/imaging/pillowresample.h"
#include "core/io/csv.h"
#include "core/tracks/handtracks.h"
#include "core/video/videoreader.h"
#include "ml/acp/acpdataset.h"
#include "ml/acp/detail/acpbatch.h"
#include "ml/acp/detail/acplosses.h"
#include "ml/acp/detail/framesequence.h"
#include "ml/acp/detail/graspmodel.h"
#include "ml/acp/detail/modelcheckpoint.h"
#include "ml/acp/detail/prefetcher.h"
#include "ml/base/detail/plateau.h"
#include "ml/base/runtime.h"
#include "ml/models/detail/statedict.h"
#include "ml/states/augment.h"
#include "ml/states/detail/losses.h"
#include "ml/states/samplerng.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>

namespace fs = std::filesystem;
using nlohmann::json;

namespace hp::ml {
namespace {

constexpr int kSize = kAcpInputSize;
constexpr std::int64_t kImageFloats = 3 * kSize * kSize;

bool isImageFile(const fs::path& p)
{
    const std::string ext = core::toLower(p.extension().string());
    return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

std::string subjectFromName(const std::string& name)
{
    static const std::regex pattern("S([0-9]+)");
    std::smatch m;
    return std::regex_search(name, m, pattern) ? m.str(0) : std::string();
}

cv::Mat decodeRgb(const std::vector<std::uint8_t>& bytes, const std::string& what)
{
    const cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
    if (bgr.empty())
        throw core::Error(core::str(what, ": stored crop does not decode"));
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return rgb;
}

std::vector<std::uint8_t> encodeJpeg(const cv::Mat& rgb)
{
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<std::uint8_t> bytes;
    cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, 95});
    return bytes;
}

/// 128x128 bilinear-resized, normalised, into `out`.
void plainInto(const cv::Mat& rgb, float* out)
{
    plainTransform(rgb, kSize, out);
}

/// GUN-71 train transform (§5.5): ColorJitter(0.8, 0.8, 0.8, 0.2) always,
/// RandomResizedCrop(128, scale 0.5..1), horizontal flip, normalise.
void gun71TrainInto(const cv::Mat& rgb, SampleRng& rng, float* out)
{
    const CropBox box = drawResizedCrop(rgb.cols, rgb.rows, rng);
    const cv::Mat crop = rgb(cv::Rect(box.left, box.top, box.width, box.height));
    RgbImage image =
        toRgbImage(core::pillowResize(crop, {kSize, kSize}, core::PillowFilter::Bilinear));
    ColorJitterStrength always;
    always.probability = 1.0;
    applyColorJitter(image, drawColorJitter(rng, always));
    if (rng.chance(0.5))
        flipHorizontal(image);
    normalizeImageNet(image);
    writeNormalized(image, out);
}

struct GraspBatch {
    torch::Tensor images; ///< B x 3 x 128 x 128
    torch::Tensor labels; ///< B int64
    torch::Tensor view1;  ///< P x 3 x 128 x 128 (empty without tracks)
    torch::Tensor view2;
};

class GraspTrainer {
public:
    GraspTrainer(const GraspTrainConfig& config, const std::vector<Gun71Image>& train,
                 const std::vector<Gun71Image>& validation,
                 const std::vector<HandTrackCrops>& tracks, TrainingObserver& observer,
                 core::Feedback& feedback)
        : m_config(config)
        , m_tracks(tracks)
        , m_observer(observer)
        , m_feedback(feedback)
        , m_device(detail::parseDevice(config.device))
        , m_plateau({0.1, 5, 1e-4, 5, 0})
    {
        feedback.setStage("load GUN-71 images");
        m_train = load(train);
        m_trainLabels.reserve(train.size());
        std::vector<std::int64_t> counts(kGun71ClassCount, 0);
        for (const Gun71Image& image : train) {
            m_trainLabels.push_back(image.label);
            ++counts[std::size_t(image.label)];
        }
        m_classWeights = detail::inverseFrequencyWeights(counts).to(m_device);
        m_validation = load(validation);
        for (const Gun71Image& image : validation)
            m_validationLabels.push_back(image.label);
        if (!config.init.empty())
            detail::loadResNetWeights(*m_net->trunk(), config.init);
        m_net->to(m_device);
        m_optimizer = std::make_unique<torch::optim::Adam>(
            m_net->parameters(),
            torch::optim::AdamOptions(config.lr).weight_decay(config.weightDecay));
        if (config.adaptation && tracks.empty())
            feedback.message(core::LogLevel::Warning,
                             "no hand tracks: training GUN-71 without the adaptation loss L_t");
    }

    bool adapting() const { return m_config.adaptation && !m_tracks.empty(); }

    void resume(const fs::path& file)
    {
        const detail::ModelCheckpoint ckpt =
            detail::readResumeCheckpoint(file, CheckpointKind::Grasp, m_config.epochs);
        detail::loadModuleState(*m_net, ckpt.model, file);
        detail::loadOptimizerState(*m_optimizer, ckpt.optimizer, file);
        if (auto plateau = ckpt.stateTensor("plateau"))
            m_plateau.setState(*plateau);
        if (auto best = ckpt.stateTensor("best"); best && best->numel() == 2) {
            m_bestMap = best->to(torch::kDouble)[0].item<double>();
            m_bestEpoch = int(best->to(torch::kDouble)[1].item<double>());
        }
        m_epoch = ckpt.info.epoch;
        m_step = ckpt.info.step;
    }

    GraspTrainResult run(const fs::path& out)
    {
        GraspTrainResult result;
        result.resumedFromEpoch = m_epoch;
        const std::int64_t totalSteps = std::int64_t(m_config.epochs) * m_config.batchesPerEpoch;
        m_feedback.setStage("train GUN-71");
        for (; m_epoch < m_config.epochs; ++m_epoch) {
            const double loss = trainEpoch(totalSteps);
            m_plateau.step(loss, *m_optimizer);
            m_observer.onMetric("epoch/loss", m_step, m_epoch + 1, loss);
            m_observer.onMetric("lr", m_step, m_epoch + 1, detail::learningRate(*m_optimizer));
            if (!m_validation.empty()) {
                const double map = validationMap();
                m_observer.onMetric("val/mAP", m_step, m_epoch + 1, map);
                if (map > m_bestMap) {
                    m_bestMap = map;
                    m_bestEpoch = m_epoch + 1;
                }
            }
            const bool stop = m_bestEpoch > 0 && m_epoch + 1 - m_bestEpoch >= m_config.patience;
            if (m_config.snapshotEvery > 0 && (m_epoch + 1) % m_config.snapshotEvery == 0 &&
                m_epoch + 1 < m_config.epochs && !stop) {
                save(snapshotPath(out, m_epoch + 1), m_epoch + 1, false);
                save(resumePath(out), m_epoch + 1, true);
                m_observer.onCheckpoint(snapshotPath(out, m_epoch + 1), m_epoch + 1, false);
            }
            if (stop) {
                m_feedback.message(core::LogLevel::Info,
                                   core::str("GUN-71: no better validation mAP for ",
                                             m_config.patience, " epochs; stopping after epoch ",
                                             m_epoch + 1));
                result.stoppedEarly = true;
                ++m_epoch;
                break;
            }
        }
        save(out, m_epoch, true);
        std::error_code ec;
        fs::remove(resumePath(out), ec);
        m_observer.onCheckpoint(out, m_epoch, true);
        result.checkpoint = out;
        result.epochs = m_epoch;
        result.steps = m_step;
        result.adapted = adapting();
        if (m_bestEpoch > 0) {
            result.bestValidationMap = m_bestMap;
            result.bestEpoch = m_bestEpoch;
        }
        return result;
    }

private:
    std::vector<std::vector<std::uint8_t>> load(const std::vector<Gun71Image>& images)
    {
        std::vector<std::vector<std::uint8_t>> out;
        out.reserve(images.size());
        for (std::size_t i = 0; i < images.size(); ++i) {
            m_feedback.throwIfCanceled();
            const std::string bytes = core::readFile(images[i].file, std::uint64_t(64) << 20);
            out.emplace_back(bytes.begin(), bytes.end());
            m_feedback.setProgress(double(i + 1), double(images.size()), "images");
        }
        return out;
    }

    cv::Mat gun71Image(const std::vector<std::vector<std::uint8_t>>& set, std::size_t i,
                       const char* what) const
    {
        const cv::Mat rgb = [&] {
            const cv::Mat bgr = cv::imdecode(set[i], cv::IMREAD_COLOR);
            cv::Mat out;
            if (!bgr.empty())
                cv::cvtColor(bgr, out, cv::COLOR_BGR2RGB);
            return out;
        }();
        if (rgb.empty())
            throw core::Error(core::str("GUN-71 ", what, " image ", i, " does not decode"));
        return rgb;
    }

    GraspBatch makeBatch(std::int64_t position) const
    {
        const int b = m_config.batch;
        GraspBatch batch;
        batch.images = torch::empty({b, 3, kSize, kSize});
        batch.labels = torch::empty({b}, torch::kLong);
        const bool pairs = adapting();
        if (pairs) {
            batch.view1 = torch::empty({b, 3, kSize, kSize});
            batch.view2 = torch::empty({b, 3, kSize, kSize});
        }
        for (int p = 0; p < b; ++p) {
            SampleRng rng(m_config.seed, std::uint64_t(m_epoch) + 1, std::uint64_t(position + p));
            const auto i = std::size_t(rng.index(std::int64_t(m_train.size())));
            gun71TrainInto(gun71Image(m_train, i, "training"), rng,
                           batch.images.data_ptr<float>() + p * kImageFloats);
            batch.labels[p] = m_trainLabels[i];
            if (!pairs)
                continue;
            // §5.5: a random track, w = min(10, L // 4), one offset ~ floor(U·(L - w)) shared by
            // both views, each view adding its own floor(U·w).
            const HandTrackCrops& track =
                m_tracks[std::size_t(rng.index(std::int64_t(m_tracks.size())))];
            const auto length = std::int64_t(track.crops.size());
            const std::int64_t w = std::min<std::int64_t>(10, length / 4);
            const auto offset = std::int64_t(std::floor(rng.uniform() * double(length - w)));
            const auto first = std::int64_t(std::floor(rng.uniform() * double(w)));
            const auto second = std::int64_t(std::floor(rng.uniform() * double(w)));
            for (const auto& [k, view] : {std::pair{offset + first, &batch.view1},
                                          std::pair{offset + second, &batch.view2}}) {
                cv::Mat crop =
                    decodeRgb(track.crops[std::size_t(std::min(k, length - 1))], track.name);
                if (track.left)
                    cv::flip(crop, crop, 1);
                simClrTransform(crop, drawSimClrParams(crop.cols, crop.rows, rng, false), kSize,
                                view->data_ptr<float>() + p * kImageFloats);
            }
        }
        return batch;
    }

    double trainEpoch(std::int64_t totalSteps)
    {
        const int batches = m_config.batchesPerEpoch;
        detail::Prefetcher<GraspBatch> loader(
            batches, 2, [&](std::int64_t i) { return makeBatch(i * m_config.batch); });
        m_net->train();
        double sum = 0;
        for (int i = 0; i < batches; ++i) {
            m_feedback.throwIfCanceled();
            std::optional<GraspBatch> batch = loader.next();
            const torch::Tensor logits = m_net->classify(batch->images.to(m_device));
            const torch::Tensor ce = torch::nn::functional::cross_entropy(
                logits, batch->labels.to(m_device),
                torch::nn::functional::CrossEntropyFuncOptions().weight(m_classWeights));
            torch::Tensor loss = ce;
            torch::Tensor lt;
            if (adapting()) {
                const torch::Tensor z1 = m_net->project(m_net->embed(batch->view1.to(m_device)));
                const torch::Tensor z2 = m_net->project(m_net->embed(batch->view2.to(m_device)));
                lt = detail::ntXentLoss(z1, z2);
                loss = loss + lt;
            }
            m_optimizer->zero_grad();
            loss.backward();
            m_optimizer->step();
            ++m_step;
            const double value = loss.item<double>();
            if (!std::isfinite(value))
                throw core::Error(core::str("GUN-71 training diverged: the loss is ", value,
                                            " at step ", m_step));
            sum += value;
            const double epochPos = m_epoch + double(i + 1) / batches;
            m_observer.onMetric("loss", m_step, epochPos, value);
            m_observer.onMetric("loss/ce", m_step, epochPos, ce.item<double>());
            if (lt.defined())
                m_observer.onMetric("loss/ntxent", m_step, epochPos, lt.item<double>());
            m_feedback.setProgress(double(m_step), double(totalSteps), "steps");
        }
        return sum / batches;
    }

    double validationMap()
    {
        m_net->eval();
        torch::NoGradGuard noGrad;
        const auto n = std::int64_t(m_validation.size());
        std::vector<float> scores;
        scores.reserve(std::size_t(n) * kGun71ClassCount);
        constexpr std::int64_t kChunk = 128;
        for (std::int64_t start = 0; start < n; start += kChunk) {
            m_feedback.throwIfCanceled();
            const std::int64_t b = std::min(kChunk, n - start);
            torch::Tensor x = torch::empty({b, 3, kSize, kSize});
            for (std::int64_t i = 0; i < b; ++i)
                plainInto(gun71Image(m_validation, std::size_t(start + i), "validation"),
                          x.data_ptr<float>() + i * kImageFloats);
            const torch::Tensor p =
                torch::softmax(m_net->classify(x.to(m_device)), 1).cpu().contiguous();
            scores.insert(scores.end(), p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
        }
        m_net->train();
        double sum = 0;
        int classes = 0;
        std::vector<double> column(static_cast<std::size_t>(n));
        std::vector<std::uint8_t> labels(static_cast<std::size_t>(n));
        for (int c = 0; c < kGun71ClassCount; ++c) {
            for (std::int64_t i = 0; i < n; ++i) {
                column[std::size_t(i)] = scores[std::size_t(i * kGun71ClassCount + c)];
                labels[std::size_t(i)] = m_validationLabels[std::size_t(i)] == c ? 1 : 0;
            }
            if (const std::optional<double> ap = core::averagePrecision(column, labels)) {
                sum += *ap;
                ++classes;
            }
        }
        return classes > 0 ? sum / classes : 0.0;
    }

    void save(const fs::path& file, int epochsDone, bool full)
    {
        json config = json::parse(m_config.toJson());
        config["adapted"] = adapting();
        detail::writeTrainingCheckpoint(
            file, CheckpointKind::Grasp, config.dump(), epochsDone, m_step, *m_net,
            {{"plateau", m_plateau.state()},
             {"best", torch::tensor({m_bestMap, double(m_bestEpoch)}, torch::kDouble)}},
            full ? m_optimizer.get() : nullptr);
    }

    const GraspTrainConfig& m_config;
    const std::vector<HandTrackCrops>& m_tracks;
    TrainingObserver& m_observer;
    core::Feedback& m_feedback;
    torch::Device m_device;
    detail::GraspNet m_net;
    std::unique_ptr<torch::optim::Adam> m_optimizer;
    detail::PlateauScheduler m_plateau;
    torch::Tensor m_classWeights;
    std::vector<std::vector<std::uint8_t>> m_train, m_validation;
    std::vector<int> m_trainLabels, m_validationLabels;
    double m_bestMap = -1;
    int m_bestEpoch = 0;
    int m_epoch = 0;
    std::int64_t m_step = 0;
};

void require(bool ok, const char* option, const std::string& reason)
{
    if (!ok)
        throw core::InvalidArgument(option, reason);
}

} // namespace

std::vector<Gun71Image> readGun71Images(const fs::path& dir)
{
    if (!fs::is_directory(dir))
        throw core::FileError(dir, "is not a folder");
    std::vector<fs::path> csvs;
    std::vector<fs::path> classDirs;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.is_regular_file() && core::toLower(entry.path().extension().string()) == ".csv")
            csvs.push_back(entry.path());
        else if (entry.is_directory() && gun71Index(entry.path().filename().string()))
            classDirs.push_back(entry.path());
    }
    std::vector<Gun71Image> out;
    if (!csvs.empty()) {
        std::sort(csvs.begin(), csvs.end());
        const core::CsvTable table = core::CsvTable::read(csvs.front(), std::uint64_t(256) << 20);
        const std::size_t fileCol = table.column("file");
        const std::size_t graspCol = table.column("grasp");
        std::optional<std::size_t> subjectCol;
        for (std::size_t c = 0; c < table.header().size(); ++c)
            if (table.header()[c] == "subject")
                subjectCol = c;
        for (const core::CsvRow& row : table.rows()) {
            const std::optional<int> label = gun71Index(row.fields[graspCol]);
            if (!label)
                throw table.rowError(row, core::str("unknown GUN-71 label '",
                                                    core::printable(row.fields[graspCol]), "'"));
            const fs::path relative = row.fields[fileCol];
            fs::path file = core::resolveInside(dir, relative);
            if (!fs::exists(file))
                file = core::resolveInside(dir / "images", relative);
            if (!fs::exists(file))
                throw table.rowError(row, core::str("image '", core::printable(row.fields[fileCol]),
                                                    "' is neither in ", dir.string(), " nor in ",
                                                    (dir / "images").string()));
            out.push_back(
                {file, *label,
                 subjectCol ? row.fields[*subjectCol] : subjectFromName(relative.string())});
        }
        return out;
    }
    if (classDirs.empty())
        throw core::FileError(dir, "holds neither a GUN-71 CSV (file,grasp,subject) nor class "
                                   "folders G01..G73");
    std::sort(classDirs.begin(), classDirs.end());
    for (const fs::path& classDir : classDirs) {
        const int label = *gun71Index(classDir.filename().string());
        std::vector<fs::path> files;
        for (const auto& entry : fs::directory_iterator(classDir))
            if (entry.is_regular_file() && isImageFile(entry.path()))
                files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        for (const fs::path& file : files)
            out.push_back({file, label, subjectFromName(file.filename().string())});
    }
    return out;
}

std::vector<HandTrackCrops> collectHandTrackCrops(const std::vector<AcpVideoSource>& videos,
                                                  core::Feedback& feedback, int minCrops)
{
    constexpr int kWidth = 456, kHeight = 256;
    std::vector<HandTrackCrops> out;
    feedback.setStage("hand tracks");
    for (std::size_t v = 0; v < videos.size(); ++v) {
        const AcpVideoSource& video = videos[v];
        const core::VideoInfo info = core::probeVideo(video.media);
        const std::vector<core::HandTrack> tracks =
            core::mineHandTracks(video.detections, info.fps, info.width, info.height);
        struct Use {
            std::size_t crops; ///< index into `out`
            std::size_t k;     ///< crop position
            const core::HandTrack* track;
        };
        std::map<std::int64_t, std::vector<Use>> wanted;
        for (const core::HandTrack& track : tracks) {
            const std::vector<int> frames = track.sampledFrames();
            if (int(frames.size()) <= minCrops)
                continue;
            const bool left = track.side == core::HandSide::Left;
            HandTrackCrops crops;
            crops.name =
                core::str(video.videoId, "_", track.start, "_", track.end, left ? "_l" : "_r");
            crops.left = left;
            crops.crops.resize(frames.size());
            for (std::size_t k = 0; k < frames.size(); ++k)
                wanted[frames[k]].push_back({out.size(), k, &track});
            out.push_back(std::move(crops));
        }
        std::vector<std::int64_t> indices;
        for (const auto& entry : wanted)
            indices.push_back(entry.first);
        detail::readFrames(
            video.media, indices, {kWidth, kHeight}, feedback,
            [&](std::int64_t frame, const cv::Mat& rgb) {
                for (const Use& use : wanted[frame]) {
                    // §2.2: pixels of the frame, then make_square (side max(w, h), centred,
                    // clipped), Pillow crop and BICUBIC to 128.
                    const core::Box b =
                        use.track->boxes[std::size_t(frame - use.track->start)].scaled(rgb.cols,
                                                                                       rgb.rows);
                    const double side = std::max(b.width(), b.height());
                    const core::Vec2 c = b.center();
                    const core::Box square{std::max(0.0, c.x - side / 2),
                                           std::max(0.0, c.y - side / 2),
                                           std::min(double(rgb.cols), c.x + side / 2),
                                           std::min(double(rgb.rows), c.y + side / 2)};
                    cv::Mat crop =
                        core::pillowCrop(rgb, square.left, square.top, square.right, square.bottom);
                    if (crop.cols < 1 || crop.rows < 1)
                        crop = cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(0));
                    out[use.crops].crops[use.k] = encodeJpeg(
                        core::pillowResize(crop, {kSize, kSize}, core::PillowFilter::Bicubic));
                }
            });
        feedback.setProgress(double(v + 1), double(videos.size()), "videos");
    }
    return out;
}

std::vector<HandTrackCrops> readHandTrackFolder(const fs::path& dir, int minCrops)
{
    if (!fs::is_directory(dir))
        throw core::FileError(dir, "is not a folder");
    std::vector<fs::path> trackDirs;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.is_directory())
            trackDirs.push_back(entry.path());
    std::sort(trackDirs.begin(), trackDirs.end());
    std::vector<HandTrackCrops> out;
    for (const fs::path& trackDir : trackDirs) {
        std::vector<std::pair<std::int64_t, fs::path>> files;
        for (const auto& entry : fs::directory_iterator(trackDir)) {
            if (!entry.is_regular_file() || !isImageFile(entry.path()))
                continue;
            try {
                files.emplace_back(core::parseInt(entry.path().stem().string(), "crop"),
                                   entry.path());
            } catch (const core::InvalidArgument&) {
                throw core::FileError(entry.path(), "crop files must be named <k>.jpg");
            }
        }
        if (int(files.size()) <= minCrops)
            continue;
        std::sort(files.begin(), files.end());
        HandTrackCrops track;
        track.name = trackDir.filename().string();
        track.left = core::endsWith(track.name, "_l");
        for (const auto& [k, file] : files) {
            const std::string bytes = core::readFile(file, std::uint64_t(16) << 20);
            track.crops.emplace_back(bytes.begin(), bytes.end());
        }
        out.push_back(std::move(track));
    }
    if (out.empty())
        throw core::FileError(
            dir, core::str("holds no hand track folder with more than ", minCrops, " crops"));
    return out;
}

void GraspTrainConfig::validate() const
{
    require(epochs >= 1 && epochs <= 100000, "--epochs",
            core::str("must be 1..100000, not ", epochs));
    require(batchesPerEpoch >= 1 && batchesPerEpoch <= 1000000, "--batches-per-epoch",
            "must be 1..1000000");
    require(batch >= 2 && batch <= 4096, "--batch", core::str("must be 2..4096, not ", batch));
    require(std::isfinite(lr) && lr > 0 && lr < 1, "--lr",
            core::str("must be in (0, 1), not ", lr));
    require(std::isfinite(weightDecay) && weightDecay >= 0, "--weight-decay", "must be 0 or more");
    require(threads >= 0 && threads <= 1024, "--threads", "must be 0..1024");
    require(snapshotEvery >= 0, "--snapshot-every", "must be 0 or more");
    require(patience >= 1, "--patience", "must be 1 or more");
}

std::string GraspTrainConfig::toJson() const
{
    return json{{"epochs", epochs},
                {"batches_per_epoch", batchesPerEpoch},
                {"batch", batch},
                {"lr", lr},
                {"weight_decay", weightDecay},
                {"seed", seed},
                {"device", device},
                {"threads", threads},
                {"init", init},
                {"adaptation", adaptation},
                {"snapshot_every", snapshotEvery},
                {"patience", patience}}
        .dump();
}

GraspTrainConfig GraspTrainConfig::fromJson(std::string_view text)
{
    GraspTrainConfig c;
    try {
        const json j = json::parse(text);
        if (!j.is_object())
            throw core::InvalidArgument("config", "not a JSON object");
        c.epochs = j.value("epochs", c.epochs);
        c.batchesPerEpoch = j.value("batches_per_epoch", c.batchesPerEpoch);
        c.batch = j.value("batch", c.batch);
        c.lr = j.value("lr", c.lr);
        c.weightDecay = j.value("weight_decay", c.weightDecay);
        c.seed = j.value("seed", c.seed);
        c.device = j.value("device", c.device);
        c.threads = j.value("threads", c.threads);
        c.init = j.value("init", c.init);
        c.adaptation = j.value("adaptation", c.adaptation);
        c.snapshotEvery = j.value("snapshot_every", c.snapshotEvery);
        c.patience = j.value("patience", c.patience);
    } catch (const json::exception& e) {
        throw core::InvalidArgument("config", core::str("bad GUN-71 training config: ", e.what()));
    }
    c.validate();
    return c;
}

GraspTrainResult trainGraspClassifier(const GraspTrainConfig& config,
                                      const std::vector<Gun71Image>& train,
                                      const std::vector<Gun71Image>& validation,
                                      const std::vector<HandTrackCrops>& tracks,
                                      const fs::path& out, const std::optional<fs::path>& resume,
                                      TrainingObserver& observer, core::Feedback& feedback)
{
    config.validate();
    if (train.empty())
        throw core::InvalidArgument("--gun71", "no GUN-71 training images");
    for (const HandTrackCrops& track : tracks)
        if (track.crops.size() < 2)
            throw core::InvalidArgument("--hand-tracks",
                                        core::str("track ", track.name, " has fewer than 2 crops"));
    configureRuntime(config.threads);
    torch::manual_seed(config.seed);
    feedback.message(core::LogLevel::Info,
                     core::str("GUN-71: ", train.size(), " training and ", validation.size(),
                               " validation images, ", tracks.size(), " hand tracks; ",
                               describeRuntime(runtimeInfo())));
    GraspTrainer trainer(config, train, validation, tracks, observer, feedback);
    if (resume)
        trainer.resume(*resume);
    return trainer.run(out);
}

namespace detail {

GraspNet loadGraspNet(const fs::path& file, torch::Device device)
{
    const ModelCheckpoint ckpt = readModelCheckpoint(file, CheckpointKind::Grasp);
    GraspNet net;
    loadModuleState(*net, ckpt.model, file);
    net->to(device);
    net->eval();
    for (torch::Tensor& p : net->parameters())
        p.set_requires_grad(false);
    return net;
}

} // namespace detail

struct GraspClassifier::Impl {
    torch::Device device;
    detail::GraspNet net;
};

GraspClassifier::GraspClassifier(const fs::path& checkpoint, std::string_view device)
{
    const torch::Device d = detail::parseDevice(device);
    m_impl = std::make_unique<Impl>(Impl{d, detail::loadGraspNet(checkpoint, d)});
}

GraspClassifier::GraspClassifier(GraspClassifier&&) noexcept = default;
GraspClassifier& GraspClassifier::operator=(GraspClassifier&&) noexcept = default;
GraspClassifier::~GraspClassifier() = default;

std::vector<std::array<float, kGraspCount>>
GraspClassifier::classify(const std::vector<cv::Mat>& crops)
{
    std::vector<std::array<float, kGraspCount>> out;
    if (crops.empty())
        return out;
    torch::NoGradGuard noGrad;
    torch::Tensor x = torch::empty({std::int64_t(crops.size()), 3, kSize, kSize});
    for (std::size_t i = 0; i < crops.size(); ++i) {
        if (crops[i].type() != CV_8UC3)
            throw core::InvalidArgument("crop", core::str("crop ", i, " is not 8-bit RGB"));
        plainInto(crops[i], x.data_ptr<float>() + std::int64_t(i) * kImageFloats);
    }
    const torch::Tensor p =
        torch::softmax(m_impl->net->classify(x.to(m_impl->device)).slice(1, 0, kGraspCount), 1)
            .cpu()
            .contiguous();
    out.resize(crops.size());
    for (std::size_t i = 0; i < crops.size(); ++i)
        std::copy_n(p.data_ptr<float>() + std::int64_t(i) * kGraspCount, kGraspCount,
                    out[i].begin());
    return out;
}

} // namespace hp::ml
