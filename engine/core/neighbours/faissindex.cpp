// SPDX-License-Identifier: GPL-3.0-or-later
// The FAISS build of FaissIndex (compiled when CMake found libfaiss-dev; nofaiss.cpp otherwise).
#include "core/neighbours/faissindex.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/log.h"
#include "core/base/text.h"

#include <faiss/AutoTune.h>
#include <faiss/IVFlib.h>
#include <faiss/Index.h>
#include <faiss/IndexHNSW.h>
#include <faiss/IndexIVF.h>
#include <faiss/IndexPreTransform.h>
#include <faiss/index_factory.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <new>
#include <regex>
#include <unordered_set>

namespace hp::core {
namespace {

using Idx = faiss::Index::idx_t;
/// Rows normalised and added per call, between which the build polls for cancellation and
/// reports progress (an HNSW build adds a few hundred to a few thousand rows per second).
constexpr std::int64_t kAddBatch = 2048;
/// HNSW candidate list per query (FAISS's default 16 is tuned for k = 1; the search asks for
/// at least 64 candidates anyway).
constexpr int kEfSearch = 128;
/// IVF lists probed per query: this fraction of them (FAISS's default is one list).
constexpr std::size_t kProbeFraction = 16;

/// `rows` rows of `dim` values from `src` into `dst`, each scaled to unit L2 norm (double
/// accumulation; a zero row stays zero so that it scores 0, as in CosineIndex).
void normaliseRows(const float* src, std::int64_t rows, int dim, float* dst)
{
    for (std::int64_t r = 0; r < rows; ++r) {
        const float* x = src + r * dim;
        double squares = 0;
        for (int i = 0; i < dim; ++i)
            squares += double(x[i]) * x[i];
        const double norm = std::sqrt(squares);
        const float scale = norm > 0 ? float(1.0 / norm) : 0.0f;
        for (int i = 0; i < dim; ++i)
            dst[r * dim + i] = x[i] * scale;
    }
}

/// FAISS's message (several lines, with its source location) as one line.
std::string oneLine(const char* what)
{
    std::string out;
    for (const char* c = what; *c; ++c) {
        const bool space = std::isspace(static_cast<unsigned char>(*c));
        if (space && (out.empty() || out.back() == ' '))
            continue;
        out += space ? ' ' : *c;
    }
    while (!out.empty() && out.back() == ' ')
        out.pop_back();
    return out;
}

/// FAISS's description with its source location ("Error in <function> at <file>:<line>: ")
/// dropped, on one line.
std::string faissReason(const char* what)
{
    std::string text = oneLine(what);
    static const std::regex location(R"(^Error in .* at [^ ]+:[0-9]+: (Error: )?)");
    return std::regex_replace(text, location, "");
}

/// Runs `work`, turning FAISS's exceptions and allocation failures into InvalidArgument
/// named `name` (FAISS reports bad descriptions, parameters and training sets by throwing).
template <typename Work>
auto translated(const std::string& name, const Work& work)
{
    try {
        return work();
    } catch (const Error&) { // ours (CanceledError included): already clear
        throw;
    } catch (const std::bad_alloc&) {
        throw InvalidArgument(name, "needs more memory than is available");
    } catch (const std::exception& e) {
        throw InvalidArgument(name, faissReason(e.what()));
    }
}

/// Refuses descriptions outside the subset this adapter accepts: FAISS's index_factory
/// aborts, divides by zero or loops on some (HNSW0, HNSW1, PQ0, NSG8, PQ4x99, ...), so only a
/// grammar known to fail by throwing is passed on, with bounded numbers:
///   [PCA<d>,] (Flat | HNSW<M> | IVF<n>[_HNSW<M>],(Flat|SQ8|SQfp16|PQ<m>) | SQ8 | SQfp16 | PQ<m>)
void checkDescription(const std::string& description, int dim, const std::string& name)
{
    static const std::regex grammar(R"(^(?:PCA([0-9]{1,6}),)?(?:Flat|HNSW([0-9]{1,4})|)"
                                    R"(IVF([0-9]{1,7})(?:_HNSW([0-9]{1,4}))?,(?:Flat|SQ8|SQfp16|)"
                                    R"(PQ([0-9]{1,5}))|SQ8|SQfp16|PQ([0-9]{1,5}))$)");
    std::smatch m;
    if (!std::regex_match(description, m, grammar))
        throw InvalidArgument(name, "is not one of flat, HNSW<M>, IVF<lists>[_HNSW<M>],"
                                    "Flat|SQ8|SQfp16|PQ<m>, SQ8, SQfp16, PQ<m> (optionally "
                                    "after PCA<dim>,)");
    auto number = [&](int group) { return m[group].matched ? std::stol(m[group].str()) : -1L; };
    const long pca = number(1);
    if (m[1].matched && (pca < 1 || pca > dim))
        throw InvalidArgument(name, str("PCA output ", pca, " is not in [1, ", dim, "]"));
    for (int group : {2, 4})
        if (m[group].matched && (number(group) < 2 || number(group) > 128))
            throw InvalidArgument(name, str("HNSW M ", number(group), " is not in [2, 128]"));
    if (m[3].matched && (number(3) < 1 || number(3) > 1048576))
        throw InvalidArgument(name, str("IVF lists ", number(3), " is not in [1, 1048576]"));
    const long codeDim = m[1].matched ? pca : dim;
    for (int group : {5, 6})
        if (m[group].matched && (number(group) < 1 || codeDim % number(group) != 0))
            throw InvalidArgument(name, str("PQ sub-quantizers ", number(group),
                                            " do not divide the dimension ", codeDim));
}

/// The index itself when it is an HNSW one (possibly after a PCA), else null.
faiss::IndexHNSW* topHnsw(faiss::Index& index)
{
    faiss::Index* inner = &index;
    if (auto* pre = dynamic_cast<faiss::IndexPreTransform*>(inner))
        inner = pre->index;
    return dynamic_cast<faiss::IndexHNSW*>(inner);
}

/// The HNSW graph of the index or of its IVF quantizer (IVF<n>_HNSW<M>), else null.
faiss::HNSW* hnswGraph(faiss::Index& index)
{
    if (faiss::IndexHNSW* hnsw = topHnsw(index))
        return &hnsw->hnsw;
    if (faiss::IndexIVF* ivf = faiss::ivflib::try_extract_index_ivf(&index))
        if (auto* quantizer = dynamic_cast<faiss::IndexHNSW*>(ivf->quantizer))
            return &quantizer->hnsw;
    return nullptr;
}

/// Sets search defaults that suit an over-fetched top-k (parameters override them).
void prepare(faiss::Index& index)
{
    if (faiss::IndexHNSW* hnsw = topHnsw(index))
        hnsw->hnsw.efSearch = kEfSearch;
    if (faiss::IndexIVF* ivf = faiss::ivflib::try_extract_index_ivf(&index)) {
        ivf->nprobe = std::clamp<std::size_t>(ivf->nlist / kProbeFraction, 1, ivf->nlist);
    }
}

/// A "name=value,..." parameter string split into its build-time and search-time parts.
struct Parameters {
    int efConstruction = -1; ///< -1 when not given
    std::string search;      ///< the rest, for faiss::ParameterSpace
};

/// Splits `text`, checking efConstruction's value (an integer in [1, kMaxEfConstruction]);
/// errors are InvalidArgument named `name`.
Parameters splitParameters(const std::string& text, const std::string& name)
{
    Parameters out;
    std::vector<std::string> search;
    for (const std::string& item : split(text, ',')) {
        const std::string_view entry = trim(item);
        const std::size_t equals = entry.find('=');
        if (trim(entry.substr(0, equals)) != "efConstruction") {
            if (!entry.empty())
                search.emplace_back(entry);
            continue;
        }
        const std::int64_t value =
            parseInt(equals == std::string_view::npos ? "" : entry.substr(equals + 1), name);
        if (value < 1 || value > FaissIndex::kMaxEfConstruction)
            throw InvalidArgument(name, str("efConstruction ", value, " is not in [1, ",
                                            FaissIndex::kMaxEfConstruction, "]"));
        out.efConstruction = int(value);
    }
    out.search = join(search, ",");
    return out;
}

/// Applies search parameters (ParameterSpace syntax) to `index`.
void setSearchParameters(faiss::Index& index, const std::string& parameters,
                         const std::string& name)
{
    if (!parameters.empty())
        translated(name, [&] {
            faiss::ParameterSpace().set_index_parameters(&index, parameters.c_str());
        });
}

} // namespace

struct FaissIndex::Impl {
    std::unique_ptr<faiss::Index> index;
    std::string description;
    std::int64_t rows = 0;
    int dim = 0;
};

bool faissBuiltIn() noexcept
{
    return true;
}

void requireFaiss() {}

FaissIndex::FaissIndex(std::span<const float> data, std::int64_t rows, int dim,
                       const std::string& kind, Feedback& feedback, const std::string& parameters)
    : m_impl(std::make_unique<Impl>())
{
    if (dim < 1 || rows < 0 || data.size() != std::size_t(rows) * std::size_t(dim))
        throw InvalidArgument("embeddings",
                              str(data.size(), " values are not ", rows, " rows of ", dim));
    if (kind.empty())
        throw InvalidArgument("FAISS index", "is empty (flat, HNSW32, IVF1024,Flat, ...)");
    m_impl->rows = rows;
    m_impl->dim = dim;
    m_impl->description = kind == "flat" ? std::string("Flat") : kind;
    const std::string name = str("FAISS index '", printable(m_impl->description), "'");
    checkDescription(m_impl->description, dim, name);
    const std::string parametersName = str("FAISS parameters '", printable(parameters), "'");
    const Parameters given = splitParameters(parameters, parametersName);
    translated(name, [&] {
        m_impl->index.reset(
            faiss::index_factory(dim, m_impl->description.c_str(), faiss::METRIC_INNER_PRODUCT));
        faiss::Index& index = *m_impl->index;
        prepare(index);
        // Parameters before the build, so that a bad one fails at once, not after minutes.
        faiss::HNSW* graph = hnswGraph(index);
        if (given.efConstruction > 0) {
            if (!graph)
                throw InvalidArgument(parametersName,
                                      str("efConstruction needs an HNSW graph, '",
                                          printable(m_impl->description), "' has none"));
            graph->efConstruction = given.efConstruction;
        }
        setSearchParameters(index, given.search, parametersName);
        feedback.message(
            LogLevel::Info,
            str("building FAISS ", printable(m_impl->description), " over ", rows, " x ", dim,
                " rows", graph ? str(" (efConstruction ", graph->efConstruction, ")") : "", "..."));
        if (!index.is_trained) {
            feedback.setStage("training");
            const std::int64_t n = std::min(rows, kMaxTrainRows);
            if (n == 0)
                throw InvalidArgument(name, "needs training rows, the embeddings have none");
            std::vector<float> sample(std::size_t(n) * dim);
            for (std::int64_t i = 0; i < n; ++i) // evenly spread over the rows
                normaliseRows(data.data() + (i * rows / n) * dim, 1, dim, sample.data() + i * dim);
            index.train(Idx(n), sample.data());
            feedback.throwIfCanceled();
        }
        feedback.setStage("adding");
        std::vector<float> batch(std::size_t(std::min(rows, kAddBatch)) * dim);
        for (std::int64_t begin = 0; begin < rows; begin += kAddBatch) {
            feedback.throwIfCanceled();
            const std::int64_t n = std::min(kAddBatch, rows - begin);
            normaliseRows(data.data() + begin * dim, n, dim, batch.data());
            index.add(Idx(n), batch.data());
            feedback.setProgress(double(begin + n), double(rows), "rows");
        }
    });
}

FaissIndex::~FaissIndex() = default;

std::int64_t FaissIndex::size() const noexcept
{
    return m_impl->rows;
}

int FaissIndex::dim() const noexcept
{
    return m_impl->dim;
}

const std::string& FaissIndex::description() const noexcept
{
    return m_impl->description;
}

int FaissIndex::efConstruction() const noexcept
{
    const faiss::HNSW* graph = hnswGraph(*m_impl->index);
    return graph ? graph->efConstruction : -1;
}

void FaissIndex::setParameters(const std::string& parameters)
{
    const std::string name = str("FAISS parameters '", printable(parameters), "'");
    if (splitParameters(parameters, name).efConstruction > 0)
        throw InvalidArgument(name, "efConstruction is a build parameter (give it when building "
                                    "the index)");
    setSearchParameters(*m_impl->index, parameters, name);
}

std::vector<NeighbourHit> FaissIndex::search(std::span<const float> query,
                                             const NeighbourQuery& options) const
{
    const std::int64_t rows = m_impl->rows;
    const int dim = m_impl->dim;
    if (query.size() != std::size_t(dim))
        throw InvalidArgument("query", str("has ", query.size(), " values, the embeddings ", dim));
    if (!options.groups.empty() && options.groups.size() != std::size_t(rows))
        throw InvalidArgument("groups", str(options.groups.size(), " groups for ", rows, " rows"));
    if (options.k < 1 || rows == 0)
        return {};
    std::vector<float> unit(static_cast<std::size_t>(dim));
    normaliseRows(query.data(), 1, dim, unit.data());
    const bool grouped = !options.groups.empty();
    auto allowed = [&](std::int64_t r) {
        return r != options.excludeRow && !(grouped && options.excludeGroup >= 0 &&
                                            options.groups[std::size_t(r)] == options.excludeGroup);
    };
    // The rules only ever skip candidates, so when `fetch` candidates do not yield k hits a
    // larger `fetch` is asked for, until the index returns fewer than asked (it has no more).
    std::int64_t fetch = std::min<std::int64_t>(rows, std::max(64, options.k * 8));
    for (;;) {
        std::vector<float> scores(static_cast<std::size_t>(fetch));
        std::vector<Idx> labels(static_cast<std::size_t>(fetch));
        translated("FAISS search", [&] {
            m_impl->index->search(1, unit.data(), Idx(fetch), scores.data(), labels.data());
        });
        std::vector<NeighbourHit> candidates;
        for (std::int64_t i = 0; i < fetch; ++i)
            if (labels[std::size_t(i)] >= 0 && labels[std::size_t(i)] < rows)
                candidates.push_back({labels[std::size_t(i)], scores[std::size_t(i)]});
        std::sort(candidates.begin(), candidates.end(), ranksBefore);
        std::vector<NeighbourHit> result;
        std::unordered_set<std::int32_t> usedGroups;
        for (const NeighbourHit& hit : candidates) {
            if (int(result.size()) >= options.k)
                break;
            if (!allowed(hit.row) ||
                (grouped && options.onePerGroup &&
                 !usedGroups.insert(options.groups[std::size_t(hit.row)]).second))
                continue;
            result.push_back(hit);
        }
        const bool exhausted = std::int64_t(candidates.size()) < fetch || fetch >= rows;
        if (int(result.size()) >= options.k || exhausted)
            return result;
        fetch = std::min(rows, fetch * 4);
    }
}

} // namespace hp::core
