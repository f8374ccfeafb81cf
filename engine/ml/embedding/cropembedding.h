// SPDX-License-Identifier: GPL-3.0-or-later
// Embedding crops with a state-feature network (reference §4.2: trunk features for the linear
// probe; §8: head features for neighbours): every crop of a project's track strips, or the
// images of a folder. The one implementation behind `handprobe embed` and the GUI's
// "Embed with checkpoint…"; the rows come out in the same order in both.
#pragma once

#include "core/base/shard.h"
#include "ml/embedding/embeddingfiles.h"
#include "ml/states/embedder.h"
#include "ml/states/strips.h"

#include <opencv2/core/mat.hpp>

#include <filesystem>
#include <functional>
#include <span>
#include <vector>

namespace hp::core {
class Feedback;
}

namespace hp::ml {

/// Receives embeddings in row order, one batch at a time (n x dim row-major floats, valid
/// during the call): an EmbeddingFileWriter, or a vector for a caller that needs them all.
using EmbeddingRowSink = std::function<void(std::span<const float> rows)>;

/// The index rows of the crops embedStripCrops() embeds, in its order: every crop of `strips`,
/// crop k of a strip after crop k - 1, of the object strips or with `hands` the hand strips
/// (strips without one are skipped), of the strips whose video `shard` contains. Ids are
/// "track/k".
std::vector<EmbeddingIndexRow> stripCropIndex(const std::vector<TrackStrip>& strips, bool hands,
                                              const core::Shard& shard);

/// Embeds the crops stripCropIndex() lists and passes their rows to `sink`. Strips are decoded
/// through a 256 MB cache. Blocking; progress in crops, cancellable per batch
/// (core::CanceledError). Throws core::FileError for a missing or malformed strip. Uses
/// `embedder` (whose batch size is `batch`) from this thread.
void embedStripCrops(Embedder& embedder, int batch, const std::vector<TrackStrip>& strips,
                     bool hands, const core::Shard& shard, const EmbeddingRowSink& sink,
                     core::Feedback& feedback);

/// The index rows of `files` for embedImageFiles(): ids are the file names.
std::vector<EmbeddingIndexRow> imageFileIndex(const std::vector<std::filesystem::path>& files);

/// Embeds the images `files` (any size, resized by the embedder) in that order. Blocking, as
/// embedStripCrops(); throws core::FileError naming a file that does not decode.
void embedImageFiles(Embedder& embedder, int batch, const std::vector<std::filesystem::path>& files,
                     const EmbeddingRowSink& sink, core::Feedback& feedback);

/// The .jpg/.jpeg/.png files of `dir` (not recursive) in sorted name order. Throws
/// core::FileError when `dir` is not a folder or holds no such image.
std::vector<std::filesystem::path> listImageFiles(const std::filesystem::path& dir);

/// Decodes an image file (at most 256 MB) to 8-bit RGB. Throws core::FileError.
cv::Mat readRgbImage(const std::filesystem::path& file);

} // namespace hp::ml
