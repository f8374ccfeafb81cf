// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/embedding/embeddingfiles.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/io/csv.h"

namespace fs = std::filesystem;

namespace hp::ml {

fs::path indexPath(const fs::path& npy)
{
    fs::path p = npy;
    p.replace_extension(".index.csv");
    return p;
}

namespace {

int checkedDim(int dim)
{
    if (dim < 1)
        throw core::InvalidArgument("dim", core::str("embedding dimension ", dim));
    return dim;
}

} // namespace

EmbeddingFileWriter::EmbeddingFileWriter(const fs::path& out, int dim,
                                         const std::vector<EmbeddingIndexRow>& index)
    : m_dim(checkedDim(dim))
    , m_npy(out, core::DType::Float32, {std::int64_t(index.size()), dim})
    , m_index(indexPath(out))
{
    std::string csv = "row,id,track,video,participant,sample\n";
    for (std::size_t r = 0; r < index.size(); ++r) {
        const auto& i = index[r];
        csv += core::str(r, ",", core::csvQuote(i.id), ",", core::csvQuote(i.track), ",",
                         core::csvQuote(i.video), ",", core::csvQuote(i.participant), ",",
                         i.sample >= 0 ? std::to_string(i.sample) : std::string(), "\n");
        if (csv.size() >= (std::size_t(1) << 20)) {
            m_index.write(csv);
            csv.clear();
        }
    }
    m_index.write(csv);
}

void EmbeddingFileWriter::append(std::span<const float> rows)
{
    if (rows.size() % std::size_t(m_dim) != 0)
        throw core::InvalidArgument(
            "rows", core::str(rows.size(), " floats are not whole rows of ", m_dim));
    m_npy.append(rows);
}

void EmbeddingFileWriter::commit()
{
    m_npy.commit();
    m_index.commit();
}

Embeddings readEmbeddings(const fs::path& file)
{
    Embeddings e;
    e.array = core::readNpy(file);
    if (e.array.dtype != core::DType::Float32 || e.array.shape.size() != 2)
        throw core::FileError(file, "expected a 2-D float32 array, got " + e.array.shapeText());
    e.rows = e.array.shape[0];
    e.dim = int(e.array.shape[1]);
    const fs::path sidecar = indexPath(file);
    if (fs::exists(sidecar)) {
        const core::CsvTable t = core::CsvTable::read(sidecar);
        const std::size_t id = t.column("id"), track = t.column("track"), video = t.column("video"),
                          participant = t.column("participant"), sample = t.column("sample");
        for (const core::CsvRow& row : t.rows()) {
            EmbeddingIndexRow r{row.fields[id], row.fields[track], row.fields[video],
                                row.fields[participant], -1};
            if (!row.fields[sample].empty())
                r.sample = int(core::parseInt(row.fields[sample], "sample"));
            e.index.push_back(std::move(r));
        }
        if (std::int64_t(e.index.size()) != e.rows)
            throw core::FileError(sidecar, core::str(e.index.size(), " rows for ", e.rows,
                                                     " embeddings in ", file.string()));
    }
    return e;
}

} // namespace hp::ml
