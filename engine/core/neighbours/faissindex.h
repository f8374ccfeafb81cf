// SPDX-License-Identifier: GPL-3.0-or-later
// Optional FAISS nearest neighbours (reference.md §8) with the query semantics of CosineIndex:
// exact (`flat`) or approximate (any index_factory string) search over large embedding sets.
#pragma once

#include "core/neighbours/cosineindex.h"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace hp::core {

class Feedback;

/// Whether this build has FAISS (CMake HP_WITH_FAISS found libfaiss-dev). Thread-safe.
bool faissBuiltIn() noexcept;
/// Throws Error "handprobe was built without FAISS (install libfaiss-dev and rebuild)" when
/// !faissBuiltIn() (as every FaissIndex constructor then does); does nothing otherwise.
void requireFaiss();

/// Cosine top-k through FAISS: rows are L2-normalised (zero rows stay zero and score 0) into
/// an inner-product index, so scores are cosines as CosineIndex's, up to float rounding.
/// `kind` is `flat` (IndexFlatIP, exact: the hits equal CosineIndex's up to float ties) or a
/// FAISS index_factory description (approximate) from the subset that FAISS 1.7.3 rejects by
/// throwing rather than by aborting: [PCA<d>,] HNSW<M> | IVF<lists>[_HNSW<M>],Flat|SQ8|SQfp16|
/// PQ<m> | SQ8 | SQfp16 | PQ<m> | Flat. An index that needs training is trained on up to
/// kMaxTrainRows rows spread evenly over the data. Search defaults: HNSW efSearch 128, IVF
/// nprobe = lists / 16 (at least 1); setParameters() changes them.
/// The index owns its normalised copy of the rows (rows x dim floats for flat and HNSW).
///
/// The diversity rules (excluded row and group, one per group) are applied to an over-fetched
/// candidate list, widened until k hits are found or the index has no more to return.
/// Thread-safe for concurrent queries after construction.
class FaissIndex {
public:
    /// Rows used to train an index that needs it (k-means of IVF, codebooks of PQ).
    static constexpr std::int64_t kMaxTrainRows = 262144;

    /// Builds `kind` over `data` (rows x dim row-major float32; copied, not borrowed),
    /// reporting the stages "training" and "adding" (rows) on `feedback` and polling it for
    /// cancellation between batches. Throws InvalidArgument for a bad shape, an unknown or
    /// unusable `kind` (FAISS's own reason in one line), Error in a build without FAISS
    /// (requireFaiss()), CanceledError when canceled.
    FaissIndex(std::span<const float> data, std::int64_t rows, int dim, const std::string& kind,
               Feedback& feedback);
    ~FaissIndex();
    FaissIndex(const FaissIndex&) = delete;
    FaissIndex& operator=(const FaissIndex&) = delete;

    std::int64_t size() const noexcept;
    int dim() const noexcept;
    /// The FAISS description built ("Flat" for `flat`).
    const std::string& description() const noexcept;

    /// Sets FAISS search parameters, e.g. "nprobe=16" (IVF) or "efSearch=128" (HNSW), as
    /// faiss::ParameterSpace spells them. Not thread-safe against concurrent queries; throws
    /// InvalidArgument naming the parameter FAISS rejected.
    void setParameters(const std::string& parameters);

    /// The best `options.k` rows under the rules of `options`, sorted by score descending,
    /// ties by ascending row. Throws InvalidArgument when the query has the wrong length or
    /// `groups` is neither empty nor one per row.
    std::vector<NeighbourHit> search(std::span<const float> query,
                                     const NeighbourQuery& options) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace hp::core
