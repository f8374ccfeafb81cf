// SPDX-License-Identifier: GPL-3.0-or-later
// Training the ACP network (reference §5.3-§5.4): the configuration with the ablation
// switches of Table S4 and trainAcp().
#pragma once

#include "ml/acp/acpsampler.h"
#include "ml/base/trainingobserver.h"
#include "ml/models/resnet.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {
class Feedback;
}

namespace hp::ml {

class AcpDataset;

/// Everything that defines an ACP training run (stored in the checkpoint and the job row).
/// Defaults are the reference's (§5.4).
struct AcpTrainConfig {
    ResNetDepth backbone = ResNetDepth::ResNet50;
    int epochs = 400;
    int itersPerEpoch = 256;
    int batch = 64;
    double lr = 1e-4;
    double weightDecay = 1e-4;
    std::uint64_t seed = 0;
    std::string device = "cpu"; ///< "cpu", "cuda" or "cuda:N"
    int threads = 0;            ///< LibTorch intra-op threads (0: all cores)
    std::string init;           ///< torchvision ResNet state dict for the encoder (empty: random)
    std::string graspModel;     ///< GUN-71 checkpoint (empty: the ROI head only)
    AcpSamplingOptions sampling;
    bool contactFilter = true;   ///< contact hands only in the metadata (--no-contact-filter)
    int checkpointEvery = 25;    ///< epochs between snapshots
    int validationEvery = 5;     ///< epochs between validation losses
    int validationItems = 10000; ///< items drawn (with replacement, seed 0) for validation

    /// Throws core::InvalidArgument naming the option ("--batch", ...) when out of range.
    void validate() const;
    /// JSON object with every field.
    std::string toJson() const;
    /// Parses toJson()'s output; missing keys keep their defaults. Throws
    /// core::InvalidArgument on malformed JSON or bad values.
    static AcpTrainConfig fromJson(std::string_view json);
};

struct AcpTrainResult {
    std::filesystem::path checkpoint; ///< the final file (--out)
    int epochs = 0;                   ///< completed epochs in the checkpoint
    std::int64_t steps = 0;
    bool graspTrained = false;     ///< the grasp head learnt from GUN-71 labels
    std::vector<double> epochLoss; ///< mean total loss of each epoch this call trained
    double imagesPerSecond = 0;    ///< end to end over this call
    int resumedFromEpoch = 0;
};

/// Trains ACP on `train` (validation losses on `validation` when it is not empty) and writes
/// `out` at the end, model-only snapshots every checkpointEvery epochs and the resume file
/// (see acpcheckpoint.h). Per step: a participant-balanced batch (built on a background
/// thread), L = L_roi + 0.5·L_grasp (the grasp term only with a GUN-71 model and hand
/// positives in the batch), Adam; per epoch: ReduceLROnPlateau on the mean training loss
/// (factor 0.1, patience 3, threshold 0.005, min lr 1e-5). Without a grasp model it trains the
/// ROI head only and says so through `feedback`. With `resume`, continues from that
/// checkpoint (model, Adam, scheduler, grasp counter, epoch); `config.epochs` may extend the
/// run.
///
/// Blocking; reports progress in steps and polls cancellation once per step (a cancel keeps
/// the last resume file). Throws core::InvalidArgument (config, empty data, CUDA missing),
/// core::FileError (--init, --grasp-model, checkpoints), core::CanceledError.
AcpTrainResult trainAcp(const AcpTrainConfig& config, const AcpDataset& train,
                        const AcpDataset& validation, const std::filesystem::path& out,
                        const std::optional<std::filesystem::path>& resume,
                        TrainingObserver& observer, core::Feedback& feedback);

} // namespace hp::ml
