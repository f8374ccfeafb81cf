// SPDX-License-Identifier: GPL-3.0-or-later
// The embedding files of `handprobe embed` for the commands that read them back (`neighbours`,
// `eval states`, `merge-shards --kind embed`, exports): defined in the engine
// (ml/embedding/embeddingfiles.h), which the GUI's embed job writes through too.
#pragma once

#include "ml/embedding/embeddingfiles.h"

namespace hp::app {

using ml::EmbeddingFileWriter;
using ml::EmbeddingIndexRow;
using ml::Embeddings;
using ml::indexPath;
using ml::readEmbeddings;

} // namespace hp::app
