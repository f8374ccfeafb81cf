// SPDX-License-Identifier: GPL-3.0-or-later
// A short ACP training run on a synthetic world and its EPIC-ROI-style AP (§6.3 resampling and
// trapezoid AP, ACP's blur) on the ROI-annotated frames of held-out participants (kitchens the
// network never saw), against a uniform and a centre-bias heatmap. The synthetic world's ROI
// ground truth marks the parts hands interact with (handles, lids, knobs), which is what ACP
// should learn to predict. The exact metric is the headline; since its appended (R = 0, P = 1)
// point gives any constant map (1 + positive rate) / 2, the same curves are also given without
// that point (trapezoid, and sklearn's step AP, where a constant map scores the positive rate)
// as labelled diagnostics. Wall and process CPU seconds per stage, with the load average. The
// held-out maps follow the paper's protocol (README: --hand_cond True): squares whose context
// shows a ground-truth hand pixel (128) are skipped; --no-hand-cond scores every square, as the
// figures of docs/acp.md before 2026-12-14 did.
// Diagnostics of why an AP is what it is: the ROI head on its own task (pixel AUC against the
// §5.1 targets of held-out patches, next to a map that only knows where in the square targets
// tend to lie, and the patch AUC of hand-centred against random squares), and the supervision
// against the ground truth (how much of the regions the frame's kept object and hand boxes
// cover, and the AP of that mask as a heatmap); overlay_*.png show both. Per kind of true
// region (drawer/handle, potato/body, ...), the mean AUC of its pixels against the frame's
// negatives, for ACP and the centre bias: which regions the AP is won or lost on. And a frame
// bootstrap of ACP's AP over the centre bias's, so a margin can be told from frame luck.
// Usage: bench_acp_synth [--out DIR] [--participants 4] [--held-out 1] [--videos 2]
//   [--seconds 20] [--backbone resnet18] [--epochs 6] [--iters 32] [--batch 32] [--lr 3e-4]
//   [--seed 0] [--threads 2] [--scales 30,50,80] [--grid 16x9] [--eval-frames 24]
//   [--max-frames 4000] [--fast] [--world DIR] [--checkpoint acp.pth] [--patches 512]
//   [--overlays 4] [--contact-detector] [--snapshot-every N] [--snapshot-ap]
//   [--validation N] [--validation-items 512] [--no-hand-cond] [--maps DIR]
//   [--roi-size 1920x1080|456x256|none] [--roi-regions parts|objects] [--no-hand]
//   [--resume acp.pth]
// --contact-detector generates the world with SynthConfig::contactDetector (touched objects
// score 0.85-0.98, so §5.1's object filter keeps them); --snapshot-every N writes a model every
// N epochs and evaluates each after training (patch diagnostics; with --snapshot-ap also the
// held-out AP), to see whether the head is still learning. --validation N keeps the N
// participants before the held-out ones out of training, measures the ROI loss on them at
// every snapshot and selects the model with the lowest one (early stopping that never looks at
// the held-out kitchens; needs --snapshot-every).
// The world it generates has ROI stills at 1920x1080 (SynthConfig::roiWidth), EPIC-ROI's size,
// for which §5.7's 30/50/80 px squares are set, and the held-out maps are made on them;
// --roi-size none scores the 456x256 video frames instead (the figures before 2026-12-14).
// --roi-regions objects generates the world with SynthConfig::roiExtent = Objects (the whole of
// every portable object is a region, as in EPIC-ROI's object categories); same videos.
// --no-hand trains the ROI-only model of the reference's nohands.yaml (`train acp --no-hand`:
// object patches, half of them positive, and no hand boxes in the target).
// --world evaluates on (and trains on) an existing synth world instead of generating one;
// --resume continues the training of an earlier run's final model (its optimiser, schedule and
// epoch; same world, split and options, --epochs counting from its start) into --out, to see
// what a longer run gives without training the first epochs again.
// --checkpoint skips the training and evaluates that model (its training world must not hold
// the held-out participants' kitchens: a world of another seed, or participants it never had).
// --maps DIR (with --world) scores the final_<stem>.png maps an earlier run wrote into DIR
// instead of running a model, e.g. to add the breakdowns to figures already computed: every
// held-out frame DIR has a map for (so not with --eval-frames).
#include "../benchsupport.h"
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/imaging/pngreader.h"
#include "core/io/hoa.h"
#include "core/synth/worldgenerator.h"
#include "core/video/videoreader.h"
#include "ml/acp/acpcheckpoint.h"
#include "ml/acp/acpdataset.h"
#include "ml/acp/acppredictor.h"
#include "ml/acp/acptraining.h"
#include "ml/acp/heatmapaccumulator.h"
#include "ml/acp/roievaluation.h"
#include "ml/base/runtime.h"
#include "ml/states/samplerng.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <span>

using namespace hp;
using bench::cpuSeconds;
using bench::loadAverage;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// The AP figures of one pooled method: the exact metric and the two diagnostics.
nlohmann::json apFigures(const core::ScoreHistogram& h)
{
    const ml::RoiCurveDiagnostics d = ml::roiCurveDiagnostics(h);
    return {{"ap", ml::roiAveragePrecision(h)},
            {"trapezoid_no_end_point", d.trapezoidNoEndPoint},
            {"step_ap", d.stepAveragePrecision}};
}

class PrintFeedback final : public core::Feedback {
protected:
    void onProgress(const core::Progress& p) override
    {
        if (p.stage != m_stage || p.done >= p.total ||
            Clock::now() - m_last > std::chrono::seconds(20)) {
            std::fprintf(stderr, "  %s: %.0f / %.0f %s\n", p.stage.c_str(), p.done, p.total,
                         p.unit.c_str());
            m_stage = p.stage;
            m_last = Clock::now();
        }
    }
    void onMessage(core::LogLevel, std::string_view text) override
    {
        std::fprintf(stderr, "  %.*s\n", int(text.size()), text.data());
    }

private:
    std::string m_stage;
    Clock::time_point m_last = Clock::now();
};

/// ROC AUC of scores against labels (Mann-Whitney U, tied scores count half); NaN without
/// both classes.
double rocAuc(std::vector<std::pair<float, bool>> samples)
{
    std::sort(samples.begin(), samples.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    double u = 0, negativesBelow = 0, positives = 0;
    for (std::size_t i = 0; i < samples.size();) {
        std::size_t j = i;
        double p = 0, n = 0;
        for (; j < samples.size() && samples[j].first == samples[i].first; ++j)
            (samples[j].second ? p : n) += 1;
        u += p * (negativesBelow + 0.5 * n);
        negativesBelow += n;
        positives += p;
        i = j;
    }
    const double negatives = negativesBelow;
    return positives > 0 && negatives > 0 ? u / (positives * negatives)
                                          : std::numeric_limits<double>::quiet_NaN();
}

/// ROC AUC of a histogram's positives against its negatives (the same Mann-Whitney U on 8-bit
/// scores); NaN without both.
double histogramAuc(const core::ScoreHistogram& h)
{
    double u = 0, negativesBelow = 0;
    for (std::size_t v = 0; v < h.positives.size(); ++v) {
        u += double(h.positives[v]) * (negativesBelow + 0.5 * double(h.negatives[v]));
        negativesBelow += double(h.negatives[v]);
    }
    const double positives = double(h.positiveCount()), negatives = double(h.negativeCount());
    return positives > 0 && negatives > 0 ? u / (positives * negatives)
                                          : std::numeric_limits<double>::quiet_NaN();
}

/// One true region of a held-out ROI frame: its kind ("drawer/handle", "jar/rim+lid") and mask.
struct TrueRegion {
    std::string kind;
    fs::path mask;
};

/// The true regions of every ROI frame of `videos`, by frame mask stem, from the world's
/// ground_truth/<VID>.json.
std::map<std::string, std::vector<TrueRegion>>
readTrueRegions(const fs::path& world, const std::vector<const core::SynthVideoSummary*>& videos)
{
    std::map<std::string, std::vector<TrueRegion>> regions;
    for (const core::SynthVideoSummary* v : videos) {
        const fs::path file = world / "ground_truth" / (v->videoId + ".json");
        const auto truth = nlohmann::json::parse(core::readFile(file));
        for (const auto& frame : truth.at("roi").at("annotated_frames")) {
            auto& list = regions[fs::path(frame.at("mask").get<std::string>()).stem().string()];
            for (const auto& r : frame.at("regions")) {
                std::string parts;
                for (const auto& part : r.at("parts"))
                    parts += (parts.empty() ? "" : "+") + part.get<std::string>();
                list.push_back({r.at("category").get<std::string>() + "/" + parts,
                                world / "ground_truth" / r.at("mask").get<std::string>()});
            }
        }
    }
    return regions;
}

/// How well the maps pick out each kind of true region: per region, the AUC of its pixels
/// against the frame's negatives, averaged by kind, for ACP (blurred as scored) and the centre
/// bias. Says which regions the pooled AP is won or lost on.
class RegionBreakdown {
public:
    /// One frame: its ground truth and 8-bit maps, scored as the pooled AP scores them.
    void add(const std::vector<TrueRegion>& regions, const cv::Mat& gt, const cv::Mat& acp8,
             const cv::Mat& centre8)
    {
        for (const TrueRegion& region : regions) {
            // The region positive, the frame's negatives negative, the rest ignored (128).
            cv::Mat regionGt(gt.size(), CV_8UC1, cv::Scalar(128));
            regionGt.setTo(0, gt == 0);
            regionGt.setTo(255, core::readPng(region.mask) == 255);
            core::ScoreHistogram acp, centre;
            ml::poolRoiFrame(acp, regionGt, acp8, ml::kAcpBlurRadius);
            ml::poolRoiFrame(centre, regionGt, centre8, 0);
            if (acp.positiveCount() == 0)
                continue; // too small to survive the resampling
            const double a = histogramAuc(acp);
            const double c = histogramAuc(centre);
            Kind& k = m_kinds[region.kind];
            ++k.regions;
            k.acpAuc += a;
            k.centreAuc += c;
            k.acpAbove += a > c;
        }
    }

    nlohmann::json toJson() const
    {
        nlohmann::json out = nlohmann::json::object();
        for (const auto& [kind, k] : m_kinds)
            out[kind] = {{"regions", k.regions},
                         {"acp_auc", k.acpAuc / k.regions},
                         {"centre_bias_auc", k.centreAuc / k.regions},
                         {"acp_above_centre", k.acpAbove}};
        return out;
    }

    void print() const
    {
        std::printf("per-region AUC against the frame's negatives (ACP blur 25 | centre bias | "
                    "regions where ACP is above):\n");
        std::vector<std::pair<std::string, Kind>> kinds(m_kinds.begin(), m_kinds.end());
        std::stable_sort(kinds.begin(), kinds.end(), [](const auto& a, const auto& b) {
            return a.second.regions > b.second.regions;
        });
        Kind all;
        for (const auto& [kind, k] : kinds) {
            std::printf("  %-22s %3d regions  %.3f | %.3f | %d\n", kind.c_str(), k.regions,
                        k.acpAuc / k.regions, k.centreAuc / k.regions, k.acpAbove);
            all.regions += k.regions;
            all.acpAuc += k.acpAuc;
            all.centreAuc += k.centreAuc;
            all.acpAbove += k.acpAbove;
        }
        if (all.regions > 0)
            std::printf("  %-22s %3d regions  %.3f | %.3f | %d\n", "all", all.regions,
                        all.acpAuc / all.regions, all.centreAuc / all.regions, all.acpAbove);
    }

private:
    struct Kind {
        int regions = 0;
        double acpAuc = 0, centreAuc = 0;
        int acpAbove = 0;
    };

    std::map<std::string, Kind> m_kinds;
};

/// The ratio of two methods' pooled AP when the frames are resampled with replacement (a frame
/// bootstrap, 2,000 resamples of a fixed seed): its 2.5, 50 and 97.5 % quantiles and the
/// share of resamples in which `a` scores above `b`. Whether a margin is more than the luck of
/// which frames were picked.
nlohmann::json bootstrapApRatio(const std::vector<core::ScoreHistogram>& a,
                                const std::vector<core::ScoreHistogram>& b)
{
    constexpr int kResamples = 2000;
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<std::size_t> pick(0, a.size() - 1);
    std::vector<double> ratios;
    int above = 0;
    for (int r = 0; r < kResamples; ++r) {
        core::ScoreHistogram sa, sb;
        for (std::size_t k = 0; k < a.size(); ++k) {
            const std::size_t f = pick(rng);
            sa += a[f];
            sb += b[f];
        }
        const double apA = ml::roiAveragePrecision(sa), apB = ml::roiAveragePrecision(sb);
        if (std::isnan(apA) || std::isnan(apB))
            continue; // a resample without positives
        ratios.push_back(apA / apB);
        above += apA > apB;
    }
    if (ratios.empty())
        return nlohmann::json();
    std::sort(ratios.begin(), ratios.end());
    const auto quantile = [&](double q) {
        return ratios[std::min(ratios.size() - 1, std::size_t(q * double(ratios.size())))];
    };
    return {{"resamples", ratios.size()},
            {"ratio_q025", quantile(0.025)},
            {"ratio_median", quantile(0.5)},
            {"ratio_q975", quantile(0.975)},
            {"share_above", double(above) / double(ratios.size())}};
}

/// The sampling of the diagnostics: the training sampler without flips and motion blur (the
/// square then lies in the frame as it is, so the predictor can cut it again).
ml::AcpSamplingOptions plainSampling(ml::AcpSamplingOptions options)
{
    options.flip = false;
    options.motionBlur = false;
    return options;
}

/// The mean 64x64 target of `count` training patches: what a network that only learnt where
/// in the square positives tend to lie would predict (CV_32FC1).
cv::Mat targetPrior(const ml::AcpDataset& data, const ml::AcpSamplingOptions& options, int count)
{
    cv::Mat sum(64, 64, CV_32FC1, cv::Scalar(0));
    int n = 0;
    ml::SampleRng pick(101);
    for (int k = 0; k < count; ++k) {
        const std::size_t item = std::size_t(pick.index(std::int64_t(data.size())));
        ml::SampleRng rng(102, 0, std::uint64_t(k));
        const auto sample = ml::sampleAcpPatch(data.image(item), data.record(item), options, rng);
        if (!sample)
            continue;
        cv::Mat t;
        sample->target.convertTo(t, CV_32F);
        sum += t;
        ++n;
    }
    return n > 0 ? cv::Mat(sum / double(n)) : sum;
}

/// The ROI head on its own task (§5.1 patches of held-out participants, no jitter): pixel AUC
/// of the 64x64 output against the target, the same for the target prior, and the patch AUC of
/// the mean output of hand-centred (positive) against hand-sized random (negative) squares; for
/// the ROI-only model (no hands), of object squares against object-sized random ones.
nlohmann::json patchDiagnostics(ml::AcpPredictor& predictor, const ml::AcpDataset& heldOut,
                                const cv::Mat& prior, const ml::AcpSamplingOptions& options,
                                int count, core::Feedback& feedback)
{
    std::vector<std::pair<float, bool>> pixels, priorPixels, patches;
    std::map<std::string, int> kinds;
    double targetPositive = 0, targetNegative = 0, meanPositive = 0, meanNegative = 0;
    const ml::PatchKind positiveKind =
        options.useHands ? ml::PatchKind::HandPositive : ml::PatchKind::Object;
    const ml::PatchKind negativeKind =
        options.useHands ? ml::PatchKind::HandNegative : ml::PatchKind::Random;
    ml::SampleRng pick(201);
    // Eight patches per frame go through the network together.
    constexpr int kPerFrame = 8;
    for (int k = 0; k < count; k += kPerFrame) {
        const std::size_t item = std::size_t(pick.index(std::int64_t(heldOut.size())));
        const cv::Mat image = heldOut.image(item);
        std::vector<ml::AcpSample> samples;
        for (int j = k; j < std::min(count, k + kPerFrame); ++j) {
            ml::SampleRng rng(202, 0, std::uint64_t(j));
            if (auto sample = ml::sampleAcpPatch(image, heldOut.record(item), options, rng))
                samples.push_back(std::move(*sample));
        }
        std::vector<core::Box> squares;
        for (const ml::AcpSample& sample : samples)
            squares.push_back(sample.square);
        predictor.runSquares(image, squares, false, feedback, [&](const ml::PatchOutputs& out) {
            for (int b = 0; b < out.count; ++b) {
                const ml::AcpSample& sample = samples[std::size_t(out.first + b)];
                ++kinds[std::string(ml::patchKindName(sample.kind))];
                const float* roi = out.roi.data() + std::size_t(b) * 64 * 64;
                double mean = 0;
                for (int i = 0; i < 64 * 64; ++i) {
                    const bool label = sample.target.data[i] != 0;
                    pixels.emplace_back(roi[i], label);
                    priorPixels.emplace_back(prior.ptr<float>()[i], label);
                    mean += roi[i];
                }
                mean /= 64 * 64;
                const double target = cv::mean(sample.target)[0];
                if (sample.kind == positiveKind) {
                    patches.emplace_back(float(mean), true);
                    meanPositive += mean;
                    targetPositive += target;
                } else if (sample.kind == negativeKind) {
                    patches.emplace_back(float(mean), false);
                    meanNegative += mean;
                    targetNegative += target;
                }
            }
        });
    }
    const std::string positiveName(ml::patchKindName(positiveKind)),
        negativeName(ml::patchKindName(negativeKind));
    const double positives = kinds[positiveName], negatives = kinds[negativeName];
    return {{"patches", pixels.size() / (64 * 64)},
            {"kinds", kinds},
            {"pixel_auc", rocAuc(std::move(pixels))},
            {"prior_pixel_auc", rocAuc(std::move(priorPixels))},
            {"patch_auc_squares", positiveName + "/" + negativeName},
            {"patch_auc", rocAuc(std::move(patches))},
            {"mean_output_positive", meanPositive / std::max(1.0, positives)},
            {"mean_output_negative", meanNegative / std::max(1.0, negatives)},
            {"mean_target_positive", targetPositive / std::max(1.0, positives)},
            {"mean_target_negative", targetNegative / std::max(1.0, negatives)}};
}

/// What ACP's supervision would mark on a frame (§5.1 step 6 on its detections): 255 in every
/// kept object box and the best hand box per side (those the options supervise), 0 elsewhere
/// (CV_8UC1, width x height).
cv::Mat supervisionMask(const core::FrameDetections& detections, int width, int height,
                        const ml::AcpSamplingOptions& options)
{
    const std::vector<core::AcpFrame> records =
        core::acpFrames(std::span(&detections, 1), /*contactOnly=*/false);
    core::AcpFrame record = records.empty() ? core::AcpFrame{} : records.front();
    if (records.empty())
        for (const core::ObjectDetection& o : detections.objects) {
            record.objects.push_back(o.box);
            record.objectScores.push_back(o.score);
        }
    return ml::acpTargetMask(ml::acpFrameBoxes(record, width, height, options), width, height,
                             options.useHands, options.useObjects);
}

/// The frame with the ground-truth regions in red, hands in blue and the supervision mask
/// tinted green, beside the prediction (RGB in, BGR out for imwrite).
cv::Mat overlay(const cv::Mat& rgb, const cv::Mat& gt, const cv::Mat& supervision,
                const cv::Mat& prediction8)
{
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::Mat marked = bgr.clone();
    marked.setTo(cv::Scalar(0, 255, 0), supervision);
    cv::addWeighted(bgr, 0.6, marked, 0.4, 0, marked);
    marked.setTo(cv::Scalar(255, 0, 0), gt == 128);
    marked.setTo(cv::Scalar(0, 0, 255), gt == 255);
    cv::Mat pred;
    cv::cvtColor(prediction8, pred, cv::COLOR_GRAY2BGR);
    cv::Mat out;
    cv::hconcat(std::vector<cv::Mat>{bgr, marked, pred}, out);
    return out;
}

/// What is fixed across the models one run evaluates: the held-out frames and their data.
struct Evaluation {
    fs::path dir;
    std::vector<std::pair<const core::SynthVideoSummary*, fs::path>> masks;
    std::map<std::string, const ml::AcpVideoSource*> sources;
    std::map<std::string, std::vector<TrueRegion>> regions; ///< by frame mask stem
    cv::Size videoSize;                                     ///< of the training frames
    const ml::AcpDataset* heldOutPatches = nullptr;         ///< null: no patch diagnostics
    cv::Mat prior;
    ml::AcpSamplingOptions sampling;
    ml::AcpSamplingOptions diagnosticSampling;
    ml::InferenceGrid grid;
    int diagnosticPatches = 0;
    bool fastPath = false;
    bool handCondition = true; ///< §5.7 hand_cond: skip squares whose context shows a GT hand
};

/// The patch diagnostics of `model` on the held-out patches, printed and returned.
nlohmann::json evaluatePatches(ml::AcpPredictor& predictor, const Evaluation& e,
                               core::Feedback& feedback)
{
    feedback.setStage("patch diagnostics");
    const auto t = Clock::now();
    const double cpu = cpuSeconds();
    nlohmann::json f = patchDiagnostics(predictor, *e.heldOutPatches, e.prior, e.diagnosticSampling,
                                        e.diagnosticPatches, feedback);
    std::printf("patch diagnostics (%s held-out patches of %zu frames, %.0f s wall, %.0f s CPU): "
                "pixel AUC %.3f (target prior %.3f), patch AUC %.3f of %s squares; mean output "
                "%.3f / %.3f (targets %.3f / %.3f)\n",
                f["patches"].dump().c_str(), e.heldOutPatches->size(), since(t), cpuSeconds() - cpu,
                f["pixel_auc"].get<double>(), f["prior_pixel_auc"].get<double>(),
                f["patch_auc"].get<double>(), f["patch_auc_squares"].get<std::string>().c_str(),
                f["mean_output_positive"].get<double>(), f["mean_output_negative"].get<double>(),
                f["mean_target_positive"].get<double>(), f["mean_target_negative"].get<double>());
    return f;
}

/// One held-out frame's 8-bit heatmap and the patches it took.
struct FrameMap {
    cv::Mat gray8;
    std::int64_t patches = 0;
};

/// Where the maps come from: a model, or the final_<stem>.png files of an earlier run.
using MapSource = std::function<FrameMap(const cv::Mat& rgb, const cv::Mat& gt,
                                         const std::string& stem, core::Feedback& feedback)>;

MapSource modelMaps(ml::AcpPredictor& predictor, const Evaluation& e)
{
    return [&predictor, &e](const cv::Mat& rgb, const cv::Mat& gt, const std::string&,
                            core::Feedback& feedback) {
        const cv::Mat* hands = e.handCondition ? &gt : nullptr;
        const ml::RoiResult roi = e.fastPath
                                      ? predictor.predictRoiFast(rgb, e.grid, hands, true, feedback)
                                      : predictor.predictRoi(rgb, e.grid, hands, true, feedback);
        return FrameMap{ml::heatmapToGray8(roi.heatmap), roi.patches};
    };
}

/// Participant ids as "P05,P06".
std::string joined(const std::set<std::string>& ids)
{
    return core::join(std::vector<std::string>(ids.begin(), ids.end()), ",");
}

MapSource savedMaps(const fs::path& dir)
{
    return [dir](const cv::Mat&, const cv::Mat& gt, const std::string& stem, core::Feedback&) {
        const fs::path file = dir / ("final_" + stem + ".png");
        cv::Mat map = core::readPng(file);
        if (map.type() != CV_8UC1 || map.size() != gt.size())
            throw core::InvalidArgument(file.string(), "not an 8-bit greyscale map of the "
                                                       "ground truth's size");
        return FrameMap{std::move(map), 0};
    };
}

/// How `modelMaps` makes the maps, in words.
std::string modelSourceName(const Evaluation& e)
{
    return std::string(e.fastPath ? "fast path" : "slow path") +
           (e.handCondition ? ", hand_cond" : "");
}

/// The held-out AP of the maps of `mapOf` against the baselines and the supervision mask
/// (writes final_*.png and overlay_*.png into `out` when `images`), with the per-region
/// breakdown and a frame bootstrap of ACP's ratio to the centre bias, printed and returned.
nlohmann::json evaluateFrames(const MapSource& mapOf, const std::string& source,
                              const Evaluation& e, const fs::path& out, bool images, int overlays,
                              core::Feedback& feedback)
{
    core::ScoreHistogram supervised;
    double gtPositive = 0, gtSupervised = 0, supervisedPixels = 0, framePixels = 0;
    core::ScoreHistogram acp, acpSharp, uniform, centre;
    std::vector<core::ScoreHistogram> acpByFrame, centreByFrame;
    cv::Mat centreMap, uniformMap;
    RegionBreakdown regions;
    int frames = 0;
    std::int64_t patches = 0;
    feedback.setStage("held-out maps");
    const auto t2 = Clock::now();
    const double cpu2 = cpuSeconds();
    std::map<std::string, std::unique_ptr<core::VideoReader>> readers;
    for (const auto& [v, maskFile] : e.masks) {
        const std::string stem = maskFile.stem().string();
        const std::int64_t index = core::parseInt(stem.substr(v->videoId.size() + 7), "frame") - 1;
        // The world's still of the frame (--roi-size) when it has one, as EPIC-ROI's frames
        // are; the video frame otherwise.
        const fs::path still = maskFile.parent_path() / (stem + ".jpg");
        cv::Mat bgr;
        if (fs::exists(still)) {
            bgr = cv::imread(still.string(), cv::IMREAD_COLOR);
            if (bgr.empty())
                throw core::FileError(still, "cannot decode the ROI still");
        } else {
            auto& reader = readers[v->videoId];
            if (!reader)
                reader = core::VideoReader::open(e.dir / v->video);
            bgr = reader->frame(index);
        }
        cv::Mat rgb;
        cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
        const cv::Mat gt = core::readPng(maskFile);
        const FrameMap map = mapOf(rgb, gt, stem, feedback);
        patches += map.patches;
        const cv::Mat& pred = map.gray8;
        if (centreMap.size() != gt.size()) { // the baselines once per frame size
            centreMap = ml::centreBiasHeatmap(gt.size());
            uniformMap = ml::uniformHeatmap(gt.size());
        }
        // At the training frames' size (the 150 px object rule is in their pixels), then
        // scaled to the ground truth's.
        cv::Mat supervision =
            supervisionMask(e.sources.at(v->videoId)->detections.at(std::size_t(index)),
                            e.videoSize.width, e.videoSize.height, e.sampling);
        if (supervision.size() != gt.size())
            cv::resize(supervision, supervision, gt.size(), 0, 0, cv::INTER_NEAREST);
        gtPositive += cv::countNonZero(gt == 255);
        gtSupervised += cv::countNonZero((gt == 255) & supervision);
        supervisedPixels += cv::countNonZero(supervision);
        framePixels += double(gt.total());
        ml::poolRoiFrame(supervised, gt, supervision, ml::kAcpBlurRadius);
        if (images) {
            cv::imwrite((out / ("final_" + stem + ".png")).string(), pred);
            if (frames < overlays)
                cv::imwrite((out / ("overlay_" + stem + ".png")).string(),
                            overlay(rgb, gt, supervision, pred));
        }
        ml::poolRoiFrame(acpByFrame.emplace_back(), gt, pred, ml::kAcpBlurRadius);
        ml::poolRoiFrame(centreByFrame.emplace_back(), gt, centreMap, 0);
        acp += acpByFrame.back();
        centre += centreByFrame.back();
        ml::poolRoiFrame(acpSharp, gt, pred, 0);
        ml::poolRoiFrame(uniform, gt, uniformMap, 0);
        if (const auto r = e.regions.find(stem); r != e.regions.end())
            regions.add(r->second, gt, pred, centreMap);
        ++frames;
    }
    const double evalWall = since(t2), evalCpu = cpuSeconds() - cpu2;
    const nlohmann::json bootstrap =
        frames > 0 ? bootstrapApRatio(acpByFrame, centreByFrame) : nlohmann::json();
    const nlohmann::json result{
        {"frames", frames},
        {"source", source},
        {"hand_condition", e.handCondition},
        {"patches", patches},
        {"inference_seconds", evalWall},
        {"inference_cpu_seconds", evalCpu},
        {"ap",
         {{"acp_blur25", apFigures(acp)},
          {"acp", apFigures(acpSharp)},
          {"centre_bias", apFigures(centre)},
          {"supervision_mask", apFigures(supervised)},
          {"uniform", apFigures(uniform)}}},
        {"acp_blur25_over_centre_bias_bootstrap", bootstrap},
        {"regions", regions.toJson()},
        {"positive_rate", double(uniform.positiveCount()) /
                              double(uniform.positiveCount() + uniform.negativeCount())},
        {"supervision",
         {{"gt_recall", gtSupervised / std::max(1.0, gtPositive)},
          {"frame_fraction", supervisedPixels / std::max(1.0, framePixels)}}}};
    std::printf("maps (%s): %lld patches on %d frames in %.0f s wall, %.0f s CPU (load %s)\n",
                source.c_str(), static_cast<long long>(patches), frames, evalWall, evalCpu,
                loadAverage().c_str());
    std::printf("EPIC-ROI-style AP (%%) on %d held-out frames, positive rate %.2f %%:\n  %-12s "
                "%6s   diagnostics: %s %s\n",
                frames, 100 * result["positive_rate"].get<double>(), "method", "AP",
                "trapezoid w/o end point", "step AP");
    std::printf("supervision mask (kept object and hand boxes of the detections): %.1f %% of "
                "the frame, holds %.1f %% of the ground-truth region pixels\n",
                100 * result["supervision"]["frame_fraction"].get<double>(),
                100 * result["supervision"]["gt_recall"].get<double>());
    for (const auto& [name, ap] : result["ap"].items())
        std::printf("  %-12s %6.1f   %23.1f %7.1f\n", name.c_str(), 100 * ap["ap"].get<double>(),
                    100 * ap["trapezoid_no_end_point"].get<double>(),
                    100 * ap["step_ap"].get<double>());
    if (!bootstrap.is_null())
        std::printf("ACP blur 25 / centre bias AP, frame bootstrap: %.2fx (95 %% interval "
                    "%.2f-%.2fx), ACP above in %.1f %% of %d resamples\n",
                    bootstrap["ratio_median"].get<double>(), bootstrap["ratio_q025"].get<double>(),
                    bootstrap["ratio_q975"].get<double>(),
                    100 * bootstrap["share_above"].get<double>(),
                    bootstrap["resamples"].get<int>());
    regions.print();
    return result;
}

/// evaluateFrames of the maps `predictor` makes.
nlohmann::json evaluateModel(ml::AcpPredictor& predictor, const Evaluation& e, const fs::path& out,
                             bool images, int overlays, core::Feedback& feedback)
{
    return evaluateFrames(modelMaps(predictor, e), modelSourceName(e), e, out, images, overlays,
                          feedback);
}

/// Prints each epoch's mean loss and learning rate as training goes, and keeps the
/// validation losses by epoch.
class EpochPrinter final : public ml::TrainingObserver {
public:
    void onMetric(std::string_view series, std::int64_t step, double epoch, double value) override
    {
        if (series == "epoch/loss") {
            m_loss = value;
        } else if (series == "lr") {
            std::printf("epoch %.0f (step %lld): loss %.4f, lr %.2g (load %s)\n", epoch,
                        static_cast<long long>(step), m_loss, value, loadAverage().c_str());
        } else if (series == "val/loss_roi") {
            validationLoss[int(std::lround(epoch))] = value;
            std::printf("epoch %.0f: validation ROI loss %.4f\n", epoch, value);
        }
    }

    std::map<int, double> validationLoss;

private:
    double m_loss = 0;
};

} // namespace

int main(int argc, char** argv)
{
    fs::path out = fs::temp_directory_path() / "bench_acp_synth";
    core::SynthConfig world;
    world.participants = 4;
    world.videosPerParticipant = 2;
    world.seconds = 20;
    world.roiWidth = 1920; // EPIC-ROI's stills, the size §5.7's squares are set for
    world.roiHeight = 1080;
    ml::AcpTrainConfig config;
    config.backbone = ml::ResNetDepth::ResNet18;
    config.epochs = 6;
    config.itersPerEpoch = 32;
    config.batch = 32;
    config.lr = 3e-4;
    config.threads = 2;
    config.checkpointEvery = 0;
    ml::InferenceGrid grid{{30, 50, 80}, 16, 9};
    std::int64_t maxFrames = 4000;
    int heldOutCount = 1, validationCount = 0, evalFrames = 24, diagnosticPatches = 512,
        overlays = 4;
    config.validationItems = 512;
    bool fastPath = false, snapshotAp = false, handCondition = true, evalFramesGiven = false;
    fs::path worldDir, checkpoint, mapsDir;
    std::optional<fs::path> resume;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            const auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
            const auto integer = [&] { return int(core::parseInt(next(), a)); };
            const auto real = [&] { return core::parseDouble(next(), a); };
            if (a == "--out")
                out = next();
            else if (a == "--participants")
                world.participants = integer();
            else if (a == "--held-out")
                heldOutCount = integer();
            else if (a == "--validation")
                validationCount = integer();
            else if (a == "--validation-items")
                config.validationItems = integer();
            else if (a == "--eval-frames") {
                evalFrames = integer();
                evalFramesGiven = true;
            } else if (a == "--patches")
                diagnosticPatches = integer();
            else if (a == "--overlays")
                overlays = integer();
            else if (a == "--no-hand")
                config.sampling.useHands = false;
            else if (a == "--no-hand-cond")
                handCondition = false;
            else if (a == "--fast")
                fastPath = true;
            else if (a == "--contact-detector")
                world.contactDetector = true;
            else if (a == "--roi-size") {
                const std::string size = next();
                if (size == "none")
                    world.roiWidth = world.roiHeight = 0;
                else
                    core::parseVideoSize(size, world.roiWidth, world.roiHeight, "--roi-size");
            } else if (a == "--roi-regions")
                world.roiExtent = core::parseRoiExtent(next());
            else if (a == "--snapshot-every")
                config.checkpointEvery = integer();
            else if (a == "--snapshot-ap")
                snapshotAp = true;
            else if (a == "--world")
                worldDir = next();
            else if (a == "--checkpoint")
                checkpoint = next();
            else if (a == "--resume")
                resume = next();
            else if (a == "--maps")
                mapsDir = next();
            else if (a == "--videos")
                world.videosPerParticipant = integer();
            else if (a == "--seconds")
                world.seconds = real();
            else if (a == "--backbone")
                config.backbone = ml::parseResNetDepth(next());
            else if (a == "--epochs")
                config.epochs = integer();
            else if (a == "--iters")
                config.itersPerEpoch = integer();
            else if (a == "--batch")
                config.batch = integer();
            else if (a == "--lr")
                config.lr = real();
            else if (a == "--seed")
                config.seed = world.seed = std::uint64_t(integer());
            else if (a == "--threads")
                config.threads = integer();
            else if (a == "--scales")
                grid.scales = ml::parseScales(next());
            else if (a == "--grid")
                ml::parseGrid(next(), grid.columns, grid.rows);
            else if (a == "--max-frames")
                maxFrames = integer();
            else {
                std::fprintf(stderr, "unknown option %s\n", a.c_str());
                return 2;
            }
        }
        std::setvbuf(stdout, nullptr, _IOLBF, 0); // results show as they come when redirected
        PrintFeedback feedback;
        ml::configureRuntime(config.threads);
        std::printf("runtime: %s\n", ml::describeRuntime(ml::runtimeInfo()).c_str());
        const auto t0 = Clock::now();
        fs::create_directories(out);
        const fs::path dir = worldDir.empty() ? out / "world" : worldDir;
        core::SynthSummary summary;
        if (worldDir.empty()) {
            summary = core::generateWorld(world, dir, feedback);
        } else {
            const auto manifest = nlohmann::json::parse(core::readFile(dir / "manifest.json"));
            for (const auto& v : manifest.at("per_video")) {
                core::SynthVideoSummary video;
                video.videoId = v.at("video_id").get<std::string>();
                video.participantId = v.at("participant_id").get<std::string>();
                video.video = v.at("video").get<std::string>();
                video.detections = v.at("detections").get<std::string>();
                summary.videos.push_back(std::move(video));
            }
            world.participants = manifest.at("participants").get<int>();
            world.contactDetector = manifest.value("contact_detector", false);
            world.roiExtent = core::parseRoiExtent(manifest.value("roi_regions", "parts"));
            world.width = manifest.at("width").get<int>();
            world.height = manifest.at("height").get<int>();
        }
        std::printf("world %s: %zu videos in %.0f s%s, ROI regions: %s\n", dir.string().c_str(),
                    summary.videos.size(), since(t0),
                    world.contactDetector ? " (contact detector)" : "",
                    std::string(core::roiExtentName(world.roiExtent)).c_str());

        // The last participants are held out, the ones before them validate.
        if (heldOutCount < 1 || validationCount < 0 ||
            heldOutCount + validationCount >= world.participants)
            throw core::InvalidArgument("--held-out", "with --validation, must leave at least "
                                                      "one participant to train on");
        if (!mapsDir.empty() &&
            (worldDir.empty() || !checkpoint.empty() || config.checkpointEvery > 0 ||
             validationCount > 0 || evalFramesGiven))
            throw core::InvalidArgument("--maps", "scores the maps of an earlier run: needs "
                                                  "--world, and no model or frame options");
        if (!mapsDir.empty()) {
            diagnosticPatches = 0; // they need a model
            evalFrames = 0;
        }
        const bool trains = checkpoint.empty() && mapsDir.empty();
        if (resume && !trains)
            throw core::InvalidArgument("--resume", "continues a training run: not with "
                                                    "--checkpoint or --maps");
        if (validationCount > 0 && (!checkpoint.empty() || config.checkpointEvery <= 0))
            throw core::InvalidArgument("--validation", "selects among snapshots: needs "
                                                        "--snapshot-every and no --checkpoint");
        config.validationEvery = validationCount > 0 ? config.checkpointEvery : 0;
        std::set<std::string> heldOut, validating;
        for (int p = world.participants - heldOutCount; p < world.participants; ++p)
            heldOut.insert(core::participantId(p));
        for (int p = world.participants - heldOutCount - validationCount;
             p < world.participants - heldOutCount; ++p)
            validating.insert(core::participantId(p));
        const std::string heldOutText = joined(heldOut);
        std::vector<ml::AcpVideoSource> train, validationSources, testSources;
        std::vector<const core::SynthVideoSummary*> test;
        for (const core::SynthVideoSummary& v : summary.videos) {
            ml::AcpVideoSource source{v.videoId, v.participantId, dir / v.video,
                                      core::readHoaPickle(dir / v.detections)};
            if (heldOut.count(v.participantId)) {
                test.push_back(&v);
                testSources.push_back(std::move(source));
            } else if (validating.count(v.participantId)) {
                validationSources.push_back(std::move(source));
            } else {
                train.push_back(std::move(source));
            }
        }
        const fs::path ckpt = checkpoint.empty() ? out / "acp.pth" : checkpoint;
        ml::AcpTrainResult r;
        double trainWall = 0, trainCpu = 0;
        ml::AcpDatasetOptions data;
        data.maxItems = maxFrames;
        ml::AcpDataset trainSet, validationSet;
        EpochPrinter observer;
        feedback.setStage("read ACP frames"); // AcpDataset::build reports progress, no stage
        if (trains || diagnosticPatches > 0) {
            trainSet = ml::AcpDataset::build(train, data, feedback);
            std::printf("training: %zu frames of %zu videos (%zu participants), %s in memory\n",
                        trainSet.size(), train.size(), trainSet.participants().size(),
                        core::formatBytes(double(trainSet.memoryBytes())).c_str());
        }
        if (!validationSources.empty()) {
            validationSet = ml::AcpDataset::build(validationSources, data, feedback);
            std::printf("validation: %zu frames of %zu videos (%zu participants), %d patches "
                        "every %d epochs\n",
                        validationSet.size(), validationSources.size(),
                        validationSet.participants().size(), config.validationItems,
                        config.validationEvery);
        }
        if (trains) {
            const auto t1 = Clock::now();
            const double cpu1 = cpuSeconds();
            r = ml::trainAcp(config, trainSet, validationSet, ckpt, resume, observer, feedback);
            trainWall = since(t1);
            trainCpu = cpuSeconds() - cpu1;
            std::printf("trained %s: epochs %d-%d x %d steps of %d in %.0f s wall, %.0f s CPU "
                        "(load %s; %.1f img/s), loss %.4f -> %.4f\n",
                        std::string(ml::resnetName(config.backbone)).c_str(),
                        r.resumedFromEpoch + 1, r.epochs, config.itersPerEpoch, config.batch,
                        trainWall, trainCpu, loadAverage().c_str(), r.imagesPerSecond,
                        r.epochLoss.front(), r.epochLoss.back());
        }

        // Held-out ROI frames, at most --eval-frames of them spread evenly in name order (with
        // --maps, those DIR has a map for).
        std::vector<std::pair<const core::SynthVideoSummary*, fs::path>> masks;
        for (const core::SynthVideoSummary* v : test)
            for (const auto& entry : fs::directory_iterator(dir / "ground_truth" / "roi")) {
                const std::string stem = entry.path().stem().string();
                if (core::startsWith(stem, v->videoId + "_frame_") &&
                    stem.find("_o") == std::string::npos && entry.path().extension() == ".png" &&
                    (mapsDir.empty() || fs::exists(mapsDir / ("final_" + stem + ".png"))))
                    masks.emplace_back(v, entry.path());
            }
        if (masks.empty())
            throw core::InvalidArgument(mapsDir.empty() ? dir.string() : mapsDir.string(),
                                        "no ROI frame of the held-out participants " + heldOutText +
                                            (mapsDir.empty() ? "" : " has a map"));
        std::sort(masks.begin(), masks.end(),
                  [](const auto& a, const auto& b) { return a.second < b.second; });
        if (evalFrames > 0 && masks.size() > std::size_t(evalFrames)) {
            std::vector<std::pair<const core::SynthVideoSummary*, fs::path>> kept;
            for (int k = 0; k < evalFrames; ++k)
                kept.push_back(masks[std::size_t(k) * masks.size() / std::size_t(evalFrames)]);
            masks = std::move(kept);
        }
        Evaluation eval;
        eval.dir = dir;
        eval.masks = std::move(masks);
        for (const ml::AcpVideoSource& v : testSources)
            eval.sources[v.videoId] = &v;
        eval.regions = readTrueRegions(dir, test);
        eval.videoSize = cv::Size(world.width, world.height);
        eval.sampling = config.sampling;
        eval.diagnosticSampling = plainSampling(config.sampling);
        eval.grid = grid;
        eval.diagnosticPatches = diagnosticPatches;
        eval.fastPath = fastPath;
        eval.handCondition = handCondition;
        ml::AcpDataset testSet;
        if (diagnosticPatches > 0) {
            ml::AcpDatasetOptions testData = data;
            testData.maxItems = 1000;
            testSet = ml::AcpDataset::build(testSources, testData, feedback);
            eval.heldOutPatches = &testSet;
            eval.prior = targetPrior(trainSet, eval.diagnosticSampling, 4 * diagnosticPatches);
        }
        // The snapshots first (oldest to newest), then the final model.
        nlohmann::json snapshots = nlohmann::json::array();
        // A resumed run wrote only the snapshots after the epoch it resumed from.
        if (trains && config.checkpointEvery > 0)
            for (int epoch =
                     (r.resumedFromEpoch / config.checkpointEvery + 1) * config.checkpointEvery;
                 epoch < config.epochs; epoch += config.checkpointEvery) {
                const fs::path file = ml::snapshotPath(ckpt, epoch);
                std::printf("snapshot after epoch %d (%s):\n", epoch, file.string().c_str());
                ml::AcpPredictor model(file, {"cpu", 256, config.threads});
                nlohmann::json figures{{"epoch", epoch}, {"checkpoint", file.string()}};
                if (eval.heldOutPatches)
                    figures["patch_diagnostics"] = evaluatePatches(model, eval, feedback);
                if (snapshotAp)
                    figures["held_out"] = evaluateModel(model, eval, out, false, 0, feedback);
                snapshots.push_back(std::move(figures));
            }
        nlohmann::json patchFigures, frameFigures;
        if (mapsDir.empty()) {
            std::printf("final model (%s):\n", ckpt.string().c_str());
            ml::AcpPredictor predictor(ckpt, {"cpu", 256, config.threads});
            if (eval.heldOutPatches)
                patchFigures = evaluatePatches(predictor, eval, feedback);
            frameFigures = evaluateModel(predictor, eval, out, true, overlays, feedback);
        } else {
            std::printf("maps of %s:\n", mapsDir.string().c_str());
            frameFigures = evaluateFrames(savedMaps(mapsDir), "maps of " + mapsDir.string(), eval,
                                          out, false, 0, feedback);
        }
        // Early stopping: the model of the lowest validation loss, scored on the held-out
        // kitchens like the others.
        nlohmann::json selection;
        if (!observer.validationLoss.empty()) {
            const auto best =
                std::min_element(observer.validationLoss.begin(), observer.validationLoss.end(),
                                 [](const auto& a, const auto& b) { return a.second < b.second; });
            const int epoch = best->first;
            nlohmann::json heldOutFigures = epoch == r.epochs ? frameFigures : nlohmann::json();
            for (const nlohmann::json& snapshot : snapshots)
                if (snapshot["epoch"] == epoch && snapshot.contains("held_out"))
                    heldOutFigures = snapshot["held_out"];
            if (heldOutFigures.is_null()) {
                std::printf("selected snapshot after epoch %d:\n", epoch);
                ml::AcpPredictor model(ml::snapshotPath(ckpt, epoch), {"cpu", 256, config.threads});
                heldOutFigures = evaluateModel(model, eval, out, false, 0, feedback);
            }
            const double acp = heldOutFigures["ap"]["acp_blur25"]["ap"].get<double>();
            const double centre = heldOutFigures["ap"]["centre_bias"]["ap"].get<double>();
            std::printf("selected by the validation ROI loss (%.4f): the model after epoch %d; "
                        "held-out ACP blur 25 AP %.2f %% against the centre bias's %.2f %% "
                        "(%.2fx)\n",
                        best->second, epoch, 100 * acp, 100 * centre, acp / centre);
            nlohmann::json losses = nlohmann::json::object();
            for (const auto& [e, loss] : observer.validationLoss)
                losses[std::to_string(e)] = loss;
            selection = {{"validation_participants", joined(validating)},
                         {"validation_frames", validationSet.size()},
                         {"validation_loss_roi", losses},
                         {"epoch", epoch},
                         {"held_out", heldOutFigures}};
        }
        nlohmann::json result = frameFigures;
        result["held_out_participants"] = heldOutText;
        result["contact_detector"] = world.contactDetector;
        result["roi_regions"] = core::roiExtentName(world.roiExtent);
        if (trains)
            result["hand_supervision"] = config.sampling.useHands;
        result["patch_diagnostics"] = patchFigures;
        result["snapshots"] = snapshots;
        result["model_selection"] = selection;
        if (mapsDir.empty())
            result["checkpoint"] = ckpt.string();
        else
            result["maps"] = mapsDir.string();
        result["train"] = {
            {"config", trains ? nlohmann::json::parse(config.toJson()) : nlohmann::json()},
            {"resumed_from", resume ? nlohmann::json{{"checkpoint", resume->string()},
                                                     {"epoch", r.resumedFromEpoch}}
                                    : nlohmann::json()},
            {"epoch_loss", r.epochLoss},
            {"images_per_second", r.imagesPerSecond},
            {"seconds", trainWall},
            {"cpu_seconds", trainCpu}};
        result["load_average_end"] = loadAverage();
        result["total_seconds"] = since(t0);
        result["total_cpu_seconds"] = cpuSeconds();
        core::writeFileAtomic(out / "results.json", result.dump(2));
        std::printf("held-out participants %s; results in %s\n", heldOutText.c_str(),
                    (out / "results.json").string().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_acp_synth: %s\n", e.what());
        return 1;
    }
    return 0;
}
