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
/// nprobe = lists / 16 (at least 1); the constructor's `parameters` or setParameters() change
/// them. The index owns its normalised copy of the rows (rows x dim floats for flat and HNSW).
///
/// Build cost (docs/states.md): `flat` and IVF build in seconds; an HNSW build inserts every
/// row with a beam search of width efConstruction (FAISS default 40), so it grows faster than
/// the rows and about linearly with efConstruction, and is slowest on unstructured (random)
/// rows: 20,000 random 512-d rows take 25 s on 2 cores.
///
/// The diversity rules (excluded row and group, one per group) are applied to an over-fetched
/// candidate list, widened until k hits are found or the index has no more to return.
/// Thread-safe for concurrent queries after construction.
class FaissIndex {
public:
    /// Rows used to train an index that needs it (k-means of IVF, codebooks of PQ).
    static constexpr std::int64_t kMaxTrainRows = 262144;

    /// HNSW efConstruction accepted: the build time grows about linearly with it, and recall
    /// stops improving long before.
    static constexpr int kMaxEfConstruction = 4096;

    /// Builds `kind` over `data` (rows x dim row-major float32; copied, not borrowed), with
    /// `parameters` ("name=value,..."): `efConstruction=N` (N in [1, kMaxEfConstruction]) sets
    /// the HNSW graph's build-time beam width (of an HNSW index or of an IVF's HNSW quantizer)
    /// before training and adding; the others are search parameters as for setParameters(),
    /// checked before the build starts. Says "building FAISS <kind> over <rows> x <dim> rows..."
    /// on `feedback` (Info), reports the stages "training" and "adding" (rows) and polls it
    /// for cancellation between batches of 2,048 rows. Throws InvalidArgument for a bad shape,
    /// an unknown or unusable `kind` or parameter (FAISS's own reason in one line), Error in a
    /// build without FAISS (requireFaiss()), CanceledError when canceled.
    FaissIndex(std::span<const float> data, std::int64_t rows, int dim, const std::string& kind,
               Feedback& feedback, const std::string& parameters = {});
    ~FaissIndex();
    FaissIndex(const FaissIndex&) = delete;
    FaissIndex& operator=(const FaissIndex&) = delete;

    std::int64_t size() const noexcept;
    int dim() const noexcept;
    /// The FAISS description built ("Flat" for `flat`).
    const std::string& description() const noexcept;

    /// The HNSW graph's efConstruction (of the index or of its IVF quantizer) it was built
    /// with, -1 for an index without one.
    int efConstruction() const noexcept;

    /// Sets FAISS search parameters, e.g. "nprobe=16" (IVF) or "efSearch=128" (HNSW), as
    /// faiss::ParameterSpace spells them. Not thread-safe against concurrent queries; throws
    /// InvalidArgument naming the parameter FAISS rejected, and for efConstruction (a build
    /// parameter: give it to the constructor).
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
