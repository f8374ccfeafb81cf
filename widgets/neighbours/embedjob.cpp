// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/neighbours/embedjob.h"

#include "core/base/error.h"
#include "db/project.h"
#include "ml/embedding/cropembedding.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/neighbours/projectstrips.h"

#include <QFile>
#include <QFileInfo>

#include <filesystem>

namespace fs = std::filesystem;

namespace hp::ui {

QString defaultEmbeddingPath(const db::Project& project, const QString& checkpoint,
                             const ml::EmbedderOptions& options)
{
    const QString name =
        QStringLiteral("%1-%2%3.npy")
            .arg(QFileInfo(checkpoint).completeBaseName(),
                 options.layer == ml::EmbeddingLayer::Head ? QStringLiteral("head")
                                                           : QStringLiteral("trunk"),
                 options.network == ml::EmbeddingNetwork::Hand ? QStringLiteral("-hand")
                                                               : QString());
    return QString::fromStdString((project.dataDir() / "embeddings").string()) + QLatin1Char('/') +
           name;
}

int submitEmbedJob(JobRunner& runner, db::Project& project, EmbedJobRequest& request)
{
    if (request.out.isEmpty())
        request.out = defaultEmbeddingPath(project, request.checkpoint, request.options);
    const bool hands = request.options.network == ml::EmbeddingNetwork::Hand;
    auto strips = std::make_shared<const std::vector<ml::TrackStrip>>(projectStrips(project));
    const QString title = QObject::tr("Embed %1 crops (%2)")
                              .arg(hands ? QObject::tr("hand") : QObject::tr("object"),
                                   QFileInfo(request.checkpoint).fileName());
    return runner.submit(
        title,
        [request, strips, hands](core::Feedback& feedback) {
            ml::Embedder embedder = ml::Embedder::load(
                QFile::encodeName(request.checkpoint).toStdString(), request.options);
            const std::vector<ml::EmbeddingIndexRow> index =
                ml::stripCropIndex(*strips, hands, core::Shard{});
            if (index.empty())
                throw core::Error(hands ? "nothing to embed: the project has no hand strips"
                                        : "nothing to embed: the project has no track strips");
            const fs::path out = QFile::encodeName(request.out).toStdString();
            fs::create_directories(out.parent_path());
            ml::EmbeddingFileWriter file(out, embedder.dim(), index);
            ml::embedStripCrops(
                embedder, request.options.batch, *strips, hands, core::Shard{},
                [&](std::span<const float> rows) { file.append(rows); }, feedback);
            file.commit();
        },
        JobRunner::Pool::Compute);
}

} // namespace hp::ui
