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

void writeEmbeddings(const fs::path& out, const std::vector<float>& values, int dim,
                     const std::vector<EmbeddingIndexRow>& index)
{
    const std::int64_t rows = std::int64_t(index.size());
    core::writeNpy(out, core::NdArray::from<float>({rows, dim}, values));
    std::string csv = "row,id,track,video,participant,sample\n";
    for (std::int64_t r = 0; r < rows; ++r) {
        const auto& i = index[std::size_t(r)];
        csv += core::str(r, ",", core::csvQuote(i.id), ",", core::csvQuote(i.track), ",",
                         core::csvQuote(i.video), ",", core::csvQuote(i.participant), ",",
                         i.sample >= 0 ? std::to_string(i.sample) : std::string(), "\n");
    }
    core::writeFileAtomic(indexPath(out), csv);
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
