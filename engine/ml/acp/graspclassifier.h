// SPDX-License-Identifier: GPL-3.0-or-later
// The GUN-71 grasp classifier that supplies ACP's grasp labels (reference §5.5): its data
// (GUN-71 hand crops, EPIC-style hand tracks for the adaptation loss L_t), its training and
// a torch-free classifier for hand crops.
#pragma once

#include "ml/acp/graspclasses.h"
#include "ml/base/trainingobserver.h"

#include <opencv2/core/mat.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::core {
class Feedback;
}

namespace hp::ml {

struct AcpVideoSource;

/// One labelled GUN-71 hand crop.
struct Gun71Image {
    std::filesystem::path file;
    int label = 0;       ///< class index 0..70 (gun71Index of its G-label)
    std::string subject; ///< "S1".."S8" when known, else ""
};

/// The images of a GUN-71 folder `dir`, in one of two layouts:
/// * a CSV in `dir` (the first *.csv, sorted by name) with columns `file`, `grasp` and
///   optionally `subject` (the layout of acp-demo/gun71_train.csv); images are `dir/<file>` or
///   `dir/images/<file>`;
/// * a folder per class, `dir/G07/*.jpg|png` (subject parsed from names like
///   `G30S1Obj1Fr0.jpg`).
/// Rows whose label is not one of the 71 are refused. Throws core::FileError naming the file
/// (and CSV line) for a missing image, an unknown label, or a folder in neither layout.
std::vector<Gun71Image> readGun71Images(const std::filesystem::path& dir);

/// The crops of one hand track (§2.2), JPEG-encoded 128x128 RGB, in frame order.
struct HandTrackCrops {
    std::string name;
    bool left = false; ///< left-hand tracks are mirrored before use (`right_only`)
    std::vector<std::vector<std::uint8_t>> crops;
};

/// Mines the hand tracks of every video with core::mineHandTracks (the reference's flags) and
/// cuts their crops from the frames (box to pixels of the 456x256 frame, squared to
/// max(w, h) about the centre, clipped to the image, Pillow crop + BICUBIC to 128x128), every
/// sample-rate frames. Keeps tracks with more than `minCrops` crops (15). Feedback: frames
/// read. Throws core::FileError for unreadable videos, CanceledError.
std::vector<HandTrackCrops> collectHandTrackCrops(const std::vector<AcpVideoSource>& videos,
                                                  core::Feedback& feedback, int minCrops = 15);

/// Hand tracks stored one folder per track (`<dir>/<track>/<k>.jpg`, the
/// `partitioned_tracks_..._split` layout of §1d(ii)); a track whose name ends in `_l` is a left
/// hand. Keeps tracks with more than `minCrops` crops. Throws core::FileError.
std::vector<HandTrackCrops> readHandTrackFolder(const std::filesystem::path& dir,
                                                int minCrops = 15);

/// The reference's GUN-71 training run (§5.5, configs/base_tsc.yaml).
struct GraspTrainConfig {
    int epochs = 60;
    int batchesPerEpoch = 64;
    int batch = 128;
    double lr = 1e-4;
    double weightDecay = 0.05;
    std::uint64_t seed = 0;
    std::string device = "cpu";
    int threads = 0;
    std::string init;       ///< torchvision ResNet-18 state dict for the trunk (empty: random)
    bool adaptation = true; ///< the NT-Xent loss L_t on hand tracks (needs tracks)
    int snapshotEvery = 3;  ///< epochs between model-only snapshots
    int patience = 20;      ///< stop after this many epochs without a better validation mAP

    void validate() const;
    std::string toJson() const;
    static GraspTrainConfig fromJson(std::string_view json);
};

struct GraspTrainResult {
    std::filesystem::path checkpoint;
    int epochs = 0;
    std::int64_t steps = 0;
    bool adapted = false; ///< L_t was used
    std::optional<double> bestValidationMap;
    int bestEpoch = 0; ///< 1-based epoch of the best validation mAP (0: none)
    bool stoppedEarly = false;
    int resumedFromEpoch = 0; ///< the epoch the resume file had reached (0: a fresh run)
};

/// Trains the GUN-71 classifier: per step a batch of GUN-71 images drawn with replacement
/// (ColorJitter(0.8,0.8,0.8,0.2), RandomResizedCrop(128, 0.5..1), flip, normalise) scored by
/// the class-weighted cross-entropy, plus (with tracks) 1.0·NT-Xent over pairs of crops of
/// random hand tracks (SimCLR transform without flip, left hands mirrored). Adam, plateau
/// schedule on the training loss (factor 0.1, patience 5, cooldown 5), a validation mAP over
/// the 71 classes each epoch when `validation` is not empty (early stop after `patience`
/// epochs without a better one), snapshots every snapshotEvery epochs, `out` at the end.
/// Blocking; progress in steps; cancellable per step. Throws core::InvalidArgument (config,
/// no images), core::FileError (images, --init, checkpoints), core::CanceledError.
GraspTrainResult trainGraspClassifier(const GraspTrainConfig& config,
                                      const std::vector<Gun71Image>& train,
                                      const std::vector<Gun71Image>& validation,
                                      const std::vector<HandTrackCrops>& tracks,
                                      const std::filesystem::path& out,
                                      const std::optional<std::filesystem::path>& resume,
                                      TrainingObserver& observer, core::Feedback& feedback);

/// A trained GUN-71 classifier for hand crops (§5.5 "inference use"). Not thread-safe; one per
/// thread.
class GraspClassifier {
public:
    /// Loads a `train grasp` checkpoint on `device`. Throws core::FileError, InvalidArgument.
    explicit GraspClassifier(const std::filesystem::path& checkpoint,
                             std::string_view device = "cpu");
    GraspClassifier(GraspClassifier&&) noexcept;
    GraspClassifier& operator=(GraspClassifier&&) noexcept;
    ~GraspClassifier();

    /// Softmax over the first 33 GUN-71 logits of each crop (128x128 CV_8UC3 RGB as
    /// acpHandCrop makes them; other sizes are resized bilinearly).
    std::vector<std::array<float, kGraspCount>> classify(const std::vector<cv::Mat>& crops);

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace hp::ml
