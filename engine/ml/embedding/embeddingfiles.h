// SPDX-License-Identifier: GPL-3.0-or-later
// The files `handprobe embed` (and the GUI's embed job) write: X.npy + X.index.csv, read back
// by `neighbours`, `eval states`, `merge-shards --kind embed` and the neighbour panel.
#pragma once

#include "core/io/npy.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace hp::ml {

/// The sidecar of X.npy: X.index.csv, one row per embedding.
std::filesystem::path indexPath(const std::filesystem::path& npy);

/// One row of X.index.csv (besides its row number).
struct EmbeddingIndexRow {
    std::string id, track, video, participant;
    int sample = -1; ///< crop index within the track's strip; -1 for folder images
};

/// Writes `values` (rows x dim, row-major float32, rows = index.size()) as X.npy and the
/// sidecar X.index.csv, each atomically. Throws core::FileError.
void writeEmbeddings(const std::filesystem::path& out, const std::vector<float>& values, int dim,
                     const std::vector<EmbeddingIndexRow>& index);

struct Embeddings {
    core::NdArray array;
    std::int64_t rows = 0;
    int dim = 0;
    std::vector<EmbeddingIndexRow> index; ///< empty when the file has no sidecar
    std::span<const float> values() const { return array.values<float>(); }
};

/// Reads X.npy (2-D float32) and, when present, X.index.csv. Throws core::FileError naming
/// the file for another dtype or shape, a malformed sidecar or a row count that disagrees.
Embeddings readEmbeddings(const std::filesystem::path& file);

} // namespace hp::ml
