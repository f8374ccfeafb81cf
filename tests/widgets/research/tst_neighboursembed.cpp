// SPDX-License-Identifier: GPL-3.0-or-later
// The neighbour panel's "Embed with checkpoint…": the in-process job (a random torchvision
// ResNet-18 on a project of one mined track, 32 px inputs) writes exactly the files of
// `handprobe embed` with the same options, lists and opens them, and a cancelled job writes
// nothing.
#include "core/base/files.h"
#include "core/tracks/minedtrack.h"
#include "core/tracks/objecttracker.h"
#include "core/tracks/sampling.h"
#include "db/project.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"
#include "ml/models/detail/resnet.h"
#include "ml/models/detail/statedict.h"
#include "ml/models/detail/torchfile.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/views/neighboursview.h"

#include "../browser/browserfixtures.h"
#include "testsupport.h"

#include <QComboBox>
#include <QLabel>
#include <QPainter>
#include <QSignalSpy>

#include <torch/torch.h>

using namespace hp;
using namespace hp::ui;
namespace fs = std::filesystem;
namespace md = hp::ml::detail;

namespace {

constexpr int kFrames = 90;
constexpr int kTimeoutMs = 120000;

/// A strip of `count` 128-pixel crops, crop k a gradient that differs per crop.
void writeStrip(const fs::path& file, int count)
{
    fs::create_directories(file.parent_path());
    QImage image(128 * count, 128, QImage::Format_RGB32);
    QPainter painter(&image);
    for (int k = 0; k < count; ++k) {
        QLinearGradient g(128 * k, 0, 128 * k + 128, 128);
        g.setColorAt(0, QColor(20 * k % 255, 200, 40));
        g.setColorAt(1, QColor(40, 20 * k % 255, 220));
        painter.fillRect(QRect(128 * k, 0, 128, 128), g);
    }
    painter.end();
    QVERIFY(image.save(QString::fromStdString(file.string())));
}

} // namespace

class TestNeighboursEmbed : public QObject {
    Q_OBJECT
    QTemporaryDir m_dir;
    fs::path m_projectFile;
    fs::path m_checkpoint;
    int m_crops = 0;
    std::unique_ptr<JobRunner> m_runner;
    std::unique_ptr<LogModel> m_log;
    std::unique_ptr<ProjectSession> m_session;

    EmbedJobRequest request(const QString& out) const
    {
        EmbedJobRequest r;
        r.checkpoint = QString::fromStdString(m_checkpoint.string());
        r.options.imageSize = 32;
        r.options.batch = 4;
        r.options.threads = 1;
        r.out = out;
        return r;
    }

private Q_SLOTS:
    void initTestCase()
    {
        torch::set_num_threads(1);
        torch::manual_seed(5);
        m_checkpoint = test::path(m_dir, "resnet18.pth");
        md::ResNet net(md::ResNetOptions{ml::ResNetDepth::ResNet18, 1000});
        md::writeTorchFile(m_checkpoint, md::tensorDict(md::moduleState(*net)));

        m_projectFile = test::path(m_dir, "p.handprobe");
        db::Project project = db::Project::create(m_projectFile);
        db::Connection& c = project.connection();
        const auto annotations = test::simpleAnnotations(kFrames);
        std::vector<core::FrameDetections> frames;
        for (int f = 0; f < kFrames; ++f)
            frames.push_back(annotations->detections.frame(f));
        const std::vector<core::ObjectTrack> linked = core::linkObjectTracks(frames);
        QCOMPARE(int(linked.size()), 1);
        std::vector<core::MinedObjectTrack> mined{
            core::mineObjectTrack(linked[0], frames, core::objectSampleRate(30), {})};
        std::vector<std::vector<core::SegmentStrips>> segments(1);
        for (std::size_t s = 0; s < mined[0].segments.size(); ++s) {
            core::SegmentStrips strips;
            strips.name = "P01_01_01_0_" + std::to_string(s);
            strips.range = mined[0].segments[s];
            strips.objectStrip = "strips/" + strips.name + ".png";
            writeStrip(project.dataDir() / strips.objectStrip, strips.range.count);
            m_crops += strips.range.count;
            segments[0].push_back(strips);
        }
        QVERIFY(m_crops > 1);
        db::writeTransaction(c, [&] {
            const std::int64_t video = db::VideoRepository(c).add(
                {0, "P01_01", "P01", "P01_01.mp4", "file", 30, kFrames, 256, 144});
            db::MiningRunRecord run;
            run.videoId = video;
            run.kind = "objects";
            db::TrackRepository(c).replaceObjectTracks(video, mined, segments, "", run);
        });
        m_runner = std::make_unique<JobRunner>();
        m_log = std::make_unique<LogModel>();
        m_session = std::make_unique<ProjectSession>(m_runner.get(), m_log.get());
        m_session->setProject(std::make_unique<db::Project>(std::move(project)));
    }

    void cleanupTestCase()
    {
        m_session.reset();
        m_runner.reset();
    }

    void embedsLikeTheCliAndOpensTheFile()
    {
        NeighboursView view(*m_session);
        Q_EMIT m_session->projectOpened();
        QSignalSpy finished(m_runner.get(), &JobRunner::jobFinished);
        const QString out = defaultEmbeddingPath(*m_session->project(),
                                                 QString::fromStdString(m_checkpoint.string()), {});
        QVERIFY(out.endsWith(QLatin1String("embeddings/resnet18-trunk.npy")));
        const int job = view.embedWithCheckpoint(request({}));
        QVERIFY(job > 0);
        QCOMPARE(view.embedWithCheckpoint(request({})), 0); // one at a time
        QTRY_VERIFY_WITH_TIMEOUT(!finished.isEmpty(), kTimeoutMs);
        QCOMPARE(finished.first().at(0).toInt(), job);
        QCOMPARE(view.embedJob(), 0);

        // Listed first (the project's embeddings folder) and searched: every other crop.
        QVERIFY(fs::exists(out.toStdString()));
        view.setK(200);
        QCOMPARE(int(view.hits().size()), m_crops - 1);
        QVERIFY2(view.status()->text().contains(QLatin1String("neighbours")),
                 qPrintable(view.status()->text()));

        // The CLI's `embed` with the same options writes the same bytes.
        const fs::path cli = test::path(m_dir, "cli.npy");
        const test::ProcessResult r = test::runHandprobe(
            {"embed", "--checkpoint", QString::fromStdString(m_checkpoint.string()), "--project",
             QString::fromStdString(m_projectFile.string()), "--image-size", "32", "--batch", "4",
             "--threads", "1", "--out", QString::fromStdString(cli.string()), "--quiet"});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QCOMPARE(core::readFile(cli), core::readFile(out.toStdString()));
        QCOMPARE(core::readFile(test::path(m_dir, "cli.index.csv")),
                 core::readFile(fs::path(out.toStdString()).replace_extension(".index.csv")));
    }

    void cancelledJobWritesNothing()
    {
        NeighboursView view(*m_session);
        QSignalSpy finished(m_runner.get(), &JobRunner::jobFinished);
        const QString out = QString::fromStdString(test::path(m_dir, "cancelled.npy").string());
        const int job = view.embedWithCheckpoint(request(out));
        QVERIFY(job > 0);
        m_runner->cancel(job);
        QTRY_VERIFY_WITH_TIMEOUT(!finished.isEmpty(), kTimeoutMs);
        QCOMPARE(view.embedJob(), 0);
        QVERIFY(!QFileInfo::exists(out));
        QVERIFY2(view.status()->text().contains(QLatin1String("stopped")),
                 qPrintable(view.status()->text()));
    }
};

QTEST_MAIN(TestNeighboursEmbed)
#include "tst_neighboursembed.moc"
