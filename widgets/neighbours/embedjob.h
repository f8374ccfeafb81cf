// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "ml/states/embedder.h"

#include <QString>

namespace hp::db {
class Project;
}

namespace hp::ui {

class JobRunner;

/// What the neighbour panel's "Embed with checkpoint…" runs: `handprobe embed --project P
/// --checkpoint CKPT --layer L --network N --out OUT` in-process.
struct EmbedJobRequest {
    QString checkpoint; ///< a `train states` checkpoint or a torchvision ResNet state dict
    ml::EmbedderOptions options;
    QString out; ///< X.npy (the index beside it); empty: defaultEmbeddingPath()
};

/// `<project>.data/embeddings/<checkpoint stem>-<layer>[-hand].npy`, the folder the panel
/// lists first.
QString defaultEmbeddingPath(const db::Project& project, const QString& checkpoint,
                             const ml::EmbedderOptions& options);

/// Submits the embedding of every crop of `project`'s strips (hand strips for the hand
/// network) as a compute job of `runner`: progress in crops and Cancel in the Jobs dock, the
/// files written atomically at the end (nothing when cancelled). The strips are listed here,
/// on the calling (GUI) thread, through the project's connection; the job then only reads
/// strip images and the checkpoint (ml::embedStripCrops, the CLI's path). Returns the job id;
/// the written path is request.out or the default. GUI thread.
int submitEmbedJob(JobRunner& runner, db::Project& project, EmbedJobRequest& request);

} // namespace hp::ui
