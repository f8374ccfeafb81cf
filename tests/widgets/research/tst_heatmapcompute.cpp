// SPDX-License-Identifier: GPL-3.0-or-later
// The heatmap view computing maps in-process from an ACP checkpoint (a tiny random ResNet-18
// network, 48 patches on a 160x96 picture): the coarse pass reaches the canvas before the
// final one, the overlay changes the pixels, a second request is a cache hit, a cancelled
// job caches nothing, the EPIC-ROI annotation of the frame is the B side, and the request is
// restored when the project is shown again. Also the display-size shrinking of big maps, and
// the predictor's cancellation chunks (what lets a superseded request free the compute pool):
// the same outputs as whole batches, and a cancel stops after one chunk.
#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/roi/roiraster.h"
#include "db/project.h"
#include "db/roirepository.h"
#include "ml/acp/acptraining.h"
#include "ml/acp/detail/acpnet.h"
#include "ml/acp/detail/modelcheckpoint.h"
#include "ml/models/detail/statedict.h"
#include "widgets/common/projectsession.h"
#include "widgets/heatmaps/heatmapcanvas.h"
#include "widgets/heatmaps/heatmapcomputer.h"
#include "widgets/heatmaps/overlayrenderer.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/log/logmodel.h"
#include "widgets/views/heatmapview.h"

#include "testsupport.h"

#include <QComboBox>
#include <QElapsedTimer>
#include <QLineEdit>
#include <QSignalSpy>

#include <opencv2/core.hpp>
#include <torch/torch.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

using namespace hp;
using namespace hp::ui;
namespace md = hp::ml::detail;
namespace fs = std::filesystem;

namespace {

constexpr int kTimeoutMs = 120000; ///< generous for a loaded 2-core CI machine

/// A random ACP checkpoint (ResNet-18 encoder), as trainAcp writes it.
void writeRandomCheckpoint(const fs::path& file)
{
    torch::manual_seed(3);
    md::AcpNet net(ml::ResNetDepth::ResNet18);
    ml::AcpTrainConfig config;
    config.backbone = ml::ResNetDepth::ResNet18;
    md::ModelCheckpoint ckpt;
    ckpt.info.kind = ml::CheckpointKind::Acp;
    ckpt.info.config = config.toJson();
    ckpt.info.epoch = 1;
    ckpt.info.step = 1;
    ckpt.model = md::moduleState(*net);
    md::writeModelCheckpoint(file, ckpt);
}

/// Smooth colour waves with no zero red (the ROI red rule leaves them alone).
QImage picture(int width, int height, int phase)
{
    QImage image(width, height, QImage::Format_RGB32);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            image.setPixel(x, y,
                           qRgb(int(128 + 90 * std::sin((x + phase) / 23.0)),
                                int(128 + 90 * std::cos(y / 17.0)),
                                int(128 + 60 * std::sin((x + y) / 31.0))));
    return image;
}

int cachedMaps(const fs::path& dir)
{
    int n = 0;
    if (fs::exists(dir))
        for (const auto& entry : fs::directory_iterator(dir))
            n += entry.path().string().ends_with(".roi.png");
    return n;
}

/// The ROI and grasp outputs of every network call of `predictor` on 16 squares, in order.
struct CallOutputs {
    std::vector<float> roi;
    std::vector<float> grasp;
    std::vector<int> counts; ///< patches per call
};

CallOutputs runSixteenSquares(ml::AcpPredictor& predictor)
{
    const cv::Mat image = rgbMat(picture(160, 96, 0));
    const std::vector<core::Box> squares = ml::inferenceSquares(160, 96, {{64}, 4, 4});
    CallOutputs out;
    core::Feedback feedback;
    predictor.runSquares(image, squares, true, feedback, [&](const ml::PatchOutputs& o) {
        out.roi.insert(out.roi.end(), o.roi.begin(), o.roi.end());
        out.grasp.insert(out.grasp.end(), o.grasp.begin(), o.grasp.end());
        out.counts.push_back(o.count);
    });
    return out;
}

float maxAbsDiff(const std::vector<float>& a, const std::vector<float>& b)
{
    float m = a.size() == b.size() ? 0.0f : INFINITY;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

int differingPixels(const QImage& a, const QImage& b)
{
    if (a.size() != b.size())
        return -1;
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            n += a.pixel(x, y) != b.pixel(x, y);
    return n;
}

} // namespace

class TestHeatmapCompute : public QObject {
    Q_OBJECT
    QTemporaryDir m_dir;
    fs::path m_checkpoint;
    fs::path m_projectFile;
    std::unique_ptr<JobRunner> m_runner;
    std::unique_ptr<LogModel> m_log;
    std::unique_ptr<ProjectSession> m_session;
    std::unique_ptr<HeatmapView> m_view;

    fs::path cacheDir() const { return m_projectFile.parent_path() / "p.data" / "heatmaps"; }

    /// Starts a computation and waits for the job of layer A to end; the passes shown.
    QList<QList<QVariant>> computeAndWait()
    {
        QSignalSpy shown(m_view.get(), &HeatmapView::mapShown);
        QSignalSpy finished(m_view->computer(), &HeatmapComputer::finished);
        if (!m_view->compute())
            return {};
        if (!finished.wait(kTimeoutMs) && finished.isEmpty())
            return {};
        return shown;
    }

private Q_SLOTS:
    void initTestCase()
    {
        torch::set_num_threads(1);
        m_checkpoint = test::path(m_dir, "acp.pth");
        writeRandomCheckpoint(m_checkpoint);
        m_projectFile = test::path(m_dir, "p.handprobe");
        auto project = std::make_unique<db::Project>(db::Project::create(m_projectFile));
        // An EPIC-ROI annotation of frame 7 of P01_01: a positive square.
        db::RoiRepository roi(project->connection());
        db::RoiFrameRecord frame{0, "P01_01_frame_0000000008", "P01_01", 8, 160, 96, "", ""};
        roi.ensureFrame(frame);
        db::RoiRegionRecord square;
        square.frameId = frame.id;
        square.region.points = {{20, 20}, {60, 20}, {60, 60}, {20, 60}};
        roi.insertRegion(square);
        // Frame 9: a hand over the left 60 columns (§5.7's hand filter).
        db::RoiFrameRecord handFrame{0, "P01_01_frame_0000000010", "P01_01", 10, 160, 96, "", ""};
        roi.ensureFrame(handFrame);
        db::RoiRegionRecord hand;
        hand.frameId = handFrame.id;
        hand.region.shape = core::RoiShape::Hand;
        hand.region.category = core::kRoiNoCategory;
        hand.region.points = {{0, 0}, {60, 0}, {60, 96}, {0, 96}};
        roi.insertRegion(hand);

        m_runner = std::make_unique<JobRunner>();
        m_log = std::make_unique<LogModel>();
        m_session = std::make_unique<ProjectSession>(m_runner.get(), m_log.get());
        m_session->setProject(std::move(project));
        m_view = std::make_unique<HeatmapView>(*m_session);
        m_view->computer()->setPredictorOptions({"cpu", 8, 1});
        m_view->resize(640, 420);
        m_view->show();
        QVERIFY(QTest::qWaitForWindowExposed(m_view.get()));
        m_view->setCheckpoint(0, QString::fromStdString(m_checkpoint.string()));
        // Two scales: the 64 px squares are the coarse pass, the 40 px ones refine it.
        m_view->scalesEdit()->setText(QStringLiteral("40,64"));
        m_view->gridEdit()->setText(QStringLiteral("6x4"));
    }

    void cleanupTestCase()
    {
        m_view.reset();
        m_runner.reset();
    }

    void refusesWithoutAPicture()
    {
        QVERIFY(!m_view->compute());
        QVERIFY2(m_view->status().contains(QLatin1String("No picture")),
                 qPrintable(m_view->status()));
    }

    void coarsePassComesFirstAndPaints()
    {
        m_view->setSourceFrame(picture(160, 96, 0), QStringLiteral("P01_01"), 3);
        const QImage before = m_view->canvas()->grab().toImage();
        const auto shown = computeAndWait();
        QVERIFY2(shown.size() >= 2, qPrintable(m_view->status()));
        QCOMPARE(shown.first().at(0).toInt(), 0);      // layer A
        QCOMPARE(shown.first().at(2).toBool(), false); // coarse first
        QCOMPARE(shown.last().at(2).toBool(), true);   // final last
        QCOMPARE(shown.last().at(3).toBool(), false);  // computed, not cached
        QCOMPARE(cachedMaps(cacheDir()), 1);
        const QImage after = m_view->canvas()->grab().toImage();
        QVERIFY(differingPixels(before, after) > 1000);
        // The final map is the exact average of 48 patches: it has values everywhere.
        const QPointF centre(80, 48);
        const double v = m_view->canvas()->valueAt(0, centre);
        QVERIFY(v >= 0 && v <= 1);
        QVERIFY(!m_view->property("hpLoading").toBool());
    }

    void secondRequestIsACacheHit()
    {
        const auto shown = computeAndWait();
        QCOMPARE(shown.size(), 1);
        QCOMPARE(shown.first().at(2).toBool(), true);
        QCOMPARE(shown.first().at(3).toBool(), true);
        QCOMPARE(cachedMaps(cacheDir()), 1);
        // The engine's lookup by key alone (no network) finds the entry, and only that one.
        ml::HeatmapSettings settings;
        settings.grid.scales = {40, 64};
        settings.grid.columns = 6;
        settings.grid.rows = 4;
        const auto hit =
            ml::lookupCachedHeatmap(m_checkpoint, cacheDir(), "P01_01:3", settings, 160, 96);
        QVERIFY(hit && hit->fromCache);
        QCOMPARE(hit->roi.cols, 160);
        QCOMPARE(double(hit->roi.at<float>(48, 80)), m_view->canvas()->valueAt(0, {80, 48}));
        QVERIFY(!ml::lookupCachedHeatmap(m_checkpoint, cacheDir(), "P01_01:4", settings, 160, 96));
        QVERIFY(!ml::lookupCachedHeatmap(m_checkpoint, cacheDir(), "P01_01:3", settings, 80, 96));
    }

    void cancelCachesNothing()
    {
        m_view->setSourceFrame(picture(160, 96, 40), QStringLiteral("P01_01"), 5);
        QSignalSpy ended(m_runner.get(), &JobRunner::jobFinished);
        QVERIFY(m_view->compute());
        // The cache lookup (a miss) comes first, off the compute pool; then the job.
        QTRY_VERIFY_WITH_TIMEOUT(m_view->computer()->job(0) > 0, kTimeoutMs);
        const int job = m_view->computer()->job(0);
        m_view->cancel();
        QVERIFY(!m_view->property("hpLoading").toBool());
        QTRY_VERIFY_WITH_TIMEOUT(!ended.isEmpty() && ended.last().at(0).toInt() == job, kTimeoutMs);
        QCOMPARE(cachedMaps(cacheDir()), 1);
        // Computing the same frame again really computes it.
        const auto shown = computeAndWait();
        QVERIFY(!shown.isEmpty());
        QCOMPARE(shown.last().at(3).toBool(), false);
        QCOMPARE(cachedMaps(cacheDir()), 2);
    }

    void chunkedCallsEqualWholeBatches()
    {
        // One batch of 16 patches in one network call, and in calls of 5 (5, 5, 5, 1).
        ml::AcpPredictor whole(m_checkpoint, {"cpu", 16, 1, 0});
        ml::AcpPredictor chunked(m_checkpoint, {"cpu", 16, 1, 5});
        QCOMPARE(whole.chunkSize(), 16);
        QCOMPARE(chunked.chunkSize(), 5);
        const CallOutputs a = runSixteenSquares(whole);
        const CallOutputs b = runSixteenSquares(chunked);
        QCOMPARE(a.counts, std::vector<int>{16});
        QCOMPARE(b.counts, (std::vector<int>{5, 5, 5, 1}));
        QCOMPARE(a.roi.size(), std::size_t(16 * 64 * 64));
        QCOMPARE(a.grasp.size(), std::size_t(16 * ml::kGraspCount));
        QVERIFY2(maxAbsDiff(a.roi, b.roi) <= 1e-5f,
                 qPrintable(QString::number(maxAbsDiff(a.roi, b.roi))));
        QVERIFY2(maxAbsDiff(a.grasp, b.grasp) <= 1e-5f,
                 qPrintable(QString::number(maxAbsDiff(a.grasp, b.grasp))));
    }

    void cancelStopsAfterOneChunk()
    {
        // Cancelled during the first call of a 16-patch batch: nothing more reaches the
        // network (whole batches would have run all 16 before the next check).
        ml::AcpPredictor predictor(m_checkpoint, {"cpu", 16, 1, 4});
        const cv::Mat image = rgbMat(picture(160, 96, 0));
        const std::vector<core::Box> squares = ml::inferenceSquares(160, 96, {{64}, 4, 4});
        core::Feedback feedback;
        int calls = 0, patches = 0;
        bool canceled = false;
        try {
            predictor.runSquares(image, squares, false, feedback, [&](const ml::PatchOutputs& o) {
                ++calls;
                patches += o.count;
                feedback.cancel(); // what the Jobs dock's Cancel does from the GUI thread
            });
        } catch (const core::CanceledError&) {
            canceled = true;
        }
        QVERIFY(canceled);
        QCOMPARE(calls, 1);
        QCOMPARE(patches, 4);
        // Cancelled before it starts: no call at all.
        calls = 0;
        QVERIFY_THROWS_EXCEPTION(core::CanceledError,
                                 predictor.runSquares(image, squares, false, feedback,
                                                      [&](const ml::PatchOutputs&) { ++calls; }));
        QCOMPARE(calls, 0);
    }

    void epicRoiTruthIsTheSecondMap()
    {
        m_view->setSourceFrame(picture(160, 96, 0), QStringLiteral("P01_01"), 7);
        m_view->setSecond(HeatmapView::Second::EpicRoiTruth);
        const auto shown = computeAndWait();
        QVERIFY(!shown.isEmpty());
        QCOMPARE(m_view->canvas()->valueAt(1, {40, 40}), 1.0);
        QCOMPARE(m_view->canvas()->valueAt(1, {100, 80}), 0.0);
        m_view->setSecond(HeatmapView::Second::None);
    }

    void requestIsRestored()
    {
        // The last successful request (frame 7), saved off the GUI thread, comes back as a
        // cache hit in a new view, which does not write the unchanged request again.
        m_view->requestSaver().waitForDone();
        const fs::path requestFile = cacheDir() / "view.json";
        QVERIFY(core::readFile(requestFile).find("\"P01_01:7\"") != std::string::npos);
        const auto old = fs::last_write_time(requestFile) - std::chrono::hours(24);
        fs::last_write_time(requestFile, old);
        HeatmapView again(*m_session);
        again.computer()->setPredictorOptions({"cpu", 8, 1});
        QSignalSpy shown(&again, &HeatmapView::mapShown);
        QSignalSpy progress(m_runner.get(), &JobRunner::jobProgress);
        m_view->hide(); // it restores too, but only once shown
        Q_EMIT m_session->projectOpened();
        again.resize(640, 420);
        again.show();
        QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty(), kTimeoutMs);
        QCOMPARE(shown.last().at(3).toBool(), true);
        QCOMPARE(again.checkpoint(0), QString::fromStdString(m_checkpoint.string()));
        QCOMPARE(again.scalesEdit()->text(), QStringLiteral("40,64"));
        QTRY_VERIFY_WITH_TIMEOUT(!again.property("hpLoading").toBool(), kTimeoutMs);
        // The new view's computer has no checkpoint loaded: the hit came without loading one.
        for (const QList<QVariant>& p : progress)
            QVERIFY2(!p.at(2).toString().contains(QLatin1String("loading")),
                     qPrintable(p.at(2).toString()));
        again.requestSaver().waitForDone();
        QCOMPARE(again.requestSaver().written(), 0);
        QVERIFY(fs::last_write_time(requestFile) == old);
    }

    void screenshotWaitsForTheRestoredMap()
    {
        // `handprobe gui --view heatmap --screenshot` shows the restored map (a cache hit):
        // compared with a run whose checkpoint is unreadable (the frame alone), the overlay
        // changes the picture. (Its settle loop once closed the window, which cancelled the job.)
        const auto screenshot = [this](const char* name) {
            const QString file = QString::fromStdString(test::path(m_dir, name).string());
            const test::ProcessResult r = test::runHandprobe(
                {"gui", "--project", QString::fromStdString(m_projectFile.string()), "--view",
                 "heatmap", "--screenshot", file, "--size", "900x600"});
            return r.exitCode == 0 ? QImage(file) : QImage();
        };
        const QImage withMap = screenshot("with-map.png");
        QVERIFY(!withMap.isNull());
        const std::string bytes = core::readFile(m_checkpoint);
        const auto written = fs::last_write_time(m_checkpoint);
        core::writeFileAtomic(m_checkpoint,
                              std::string(bytes.size(), 'x')); // same size, unreadable
        fs::last_write_time(m_checkpoint, written);
        const QImage frameOnly = screenshot("frame-only.png");
        core::writeFileAtomic(m_checkpoint, bytes);
        fs::last_write_time(m_checkpoint, written);
        QVERIFY(!frameOnly.isNull());
        QVERIFY2(differingPixels(withMap, frameOnly) > 2000,
                 qPrintable(QString::number(differingPixels(withMap, frameOnly))));
    }

    void cachedMapShowsWhileThePoolIsBusy()
    {
        // A long compute job (a t-SNE, an embedding) holds the serialized compute pool: the
        // cached frame 3 still shows at once, without a job, looked up on the loader thread.
        std::atomic<bool> release{false};
        const int blocker = m_runner->submit(QStringLiteral("busy"), [&release](core::Feedback& f) {
            while (!release) {
                f.throwIfCanceled();
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
            }
        });
        QSignalSpy ended(m_runner.get(), &JobRunner::jobFinished);
        QSignalSpy shown(m_view.get(), &HeatmapView::mapShown);
        QSignalSpy finished(m_view->computer(), &HeatmapComputer::finished);
        m_view->setSourceFrame(picture(160, 96, 0), QStringLiteral("P01_01"), 3);
        QElapsedTimer clock;
        clock.start();
        const bool started = m_view->compute();
        const bool hit = started && finished.wait(10000);
        const qint64 ms = clock.elapsed();
        const int job = m_view->computer()->job(0);
        release = true;
        QTRY_VERIFY_WITH_TIMEOUT(!ended.isEmpty() && ended.last().at(0).toInt() == blocker,
                                 kTimeoutMs);
        QVERIFY2(hit, qPrintable(m_view->status()));
        qInfo("cache hit shown %lld ms after the request, behind a busy pool", ms);
        QCOMPARE(shown.size(), 1);
        QCOMPARE(shown.first().at(2).toBool(), true); // final
        QCOMPARE(shown.first().at(3).toBool(), true); // from the cache
        QCOMPARE(job, 0);
        QVERIFY(!m_view->property("hpLoading").toBool());
    }

    void handFilterOfAProjectFrame()
    {
        // Frame 9's EPIC-ROI annotation has a hand over the left 60 columns: §5.7 skips every
        // square whose context touches it, so the left edge gets no value (0) while the right
        // one has; the map is cached under the mask's key, not under the unmasked one.
        m_view->setSourceFrame(picture(160, 96, 0), QStringLiteral("P01_01"), 9);
        const auto shown = computeAndWait();
        QVERIFY2(!shown.isEmpty(), qPrintable(m_view->status()));
        QCOMPARE(shown.last().at(3).toBool(), false);
        QCOMPARE(m_view->canvas()->valueAt(0, {10, 48}), 0.0);
        QVERIFY(m_view->canvas()->valueAt(0, {150, 48}) > 0);
        ml::HeatmapSettings settings;
        settings.grid.scales = {40, 64};
        settings.grid.columns = 6;
        settings.grid.rows = 4;
        db::RoiRepository roi(m_session->project()->connection());
        const cv::Mat gt = core::gtLayer(
            roi.composedRaster(*roi.frameByName("P01_01_frame_0000000010")), {"1234", 0});
        cv::Mat mask(gt.size(), CV_8UC1, cv::Scalar(0));
        mask.setTo(128, gt == core::kGtHand);
        QVERIFY(cv::countNonZero(mask.colRange(0, 59)) == 59 * 96);
        QCOMPARE(cv::countNonZero(mask.colRange(61, 160)), 0);
        QVERIFY(!ml::lookupCachedHeatmap(m_checkpoint, cacheDir(), "P01_01:9", settings, 160, 96));
        QVERIFY(ml::lookupCachedHeatmap(m_checkpoint, cacheDir(), "P01_01:9", settings, 160, 96,
                                        &mask));
        // The same pixels as a loose image have no hand filter: values at the left edge too.
        m_view->setSourceFrame(picture(160, 96, 0), QStringLiteral("P01_01"), 11);
        QVERIFY(!computeAndWait().isEmpty());
        QVERIFY(m_view->canvas()->valueAt(0, {10, 48}) > 0);
    }

    void bigMapsRenderShrunk()
    {
        HeatmapImage big{2000, 1000, std::vector<float>(2000 * 1000, 0.25f)};
        big.values[0] = NAN;
        const HeatmapImage small = shrinkHeatmap(big, 1024);
        QCOMPARE(small.width, 1024);
        QCOMPARE(small.height, 512);
        QVERIFY(std::isnan(small.at(0, 0)));
        QCOMPARE(small.at(500, 300), 0.25f);
        QCOMPARE(shrinkHeatmap(small, 1024).width, 1024); // fits: unchanged
        // The canvas keeps the full map for hover values.
        HeatmapCanvas canvas;
        canvas.setHeatmap(0, big);
        QCOMPARE(canvas.frameSize(), QSize(2000, 1000));
        QCOMPARE(canvas.valueAt(0, {1999, 999}), 0.25);
    }

    void scalesTipNamesTheReferenceGeometry()
    {
        // The sizes are the picture's pixels; on an EPIC video frame the reference's 1080p
        // squares are four times smaller, and the tooltip says so.
        m_view->setSourceFrame(picture(456, 256, 0), QStringLiteral("P01_01"), 5);
        const QString tip = m_view->scalesEdit()->toolTip();
        QVERIFY2(
            tip.contains(QLatin1String("456x256 picture the same geometry is 7.125,11.875,19")),
            qPrintable(tip));
        m_view->setSourceFrame(picture(1920, 1080, 0), QStringLiteral("P01_01"), 6);
        QVERIFY(!m_view->scalesEdit()->toolTip().contains(QLatin1String("same geometry")));
    }
};

QTEST_MAIN(TestHeatmapCompute)
#include "tst_heatmapcompute.moc"
