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

/// Writes X.npy and its sidecar X.index.csv with the rows known up front (`index`) and the
/// embeddings streamed in row order, so an embedding run holds one batch, not the whole
/// matrix. Both files appear at commit(), each atomically; without commit() neither does.
/// Not thread-safe.
class EmbeddingFileWriter {
public:
    /// Creates both temporary files and writes the sidecar. Throws core::FileError, or
    /// core::InvalidArgument for dim < 1.
    EmbeddingFileWriter(const std::filesystem::path& out, int dim,
                        const std::vector<EmbeddingIndexRow>& index);

    /// Appends whole rows (a multiple of dim floats). Throws core::InvalidArgument for a
    /// partial row or more rows than the index, core::FileError when writing fails.
    void append(std::span<const float> rows);

    /// Throws core::InvalidArgument when fewer rows than the index were appended.
    void commit();

private:
    int m_dim;
    core::NpyStreamWriter m_npy;
    core::AtomicFileWriter m_index;
};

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
