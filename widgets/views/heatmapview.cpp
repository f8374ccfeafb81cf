// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/views/heatmapview.h"

#include "core/base/files.h"
#include "core/io/npy.h"
#include "core/roi/roiraster.h"
#include "core/roi/roiregion.h"
#include "db/connection.h"
#include "db/handmask.h"
#include "db/project.h"
#include "db/roirepository.h"
#include "ml/acp/acppredictor.h"
#include "ml/acp/graspclasses.h"
#include "ml/acp/heatmappredictor.h"
#include "widgets/common/projectsession.h"
#include "widgets/heatmaps/colormap.h"
#include "widgets/heatmaps/graspselector.h"
#include "widgets/heatmaps/heatmapcanvas.h"
#include "widgets/heatmaps/heatmapcomputer.h"
#include "widgets/jobs/jobrunner.h"

#include <QComboBox>
#include <QDateTime>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QImageReader>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fs = std::filesystem;

namespace hp::ui {
namespace {

/// Item roles of the checkpoint boxes.
constexpr int kPathRole = Qt::UserRole;
constexpr int kEntryRole = Qt::UserRole + 1;
enum Entry { kNone, kCheckpoint, kTruth, kBrowse };

/// The first pass: 32 of the largest squares (§5.7's 80 px on 80x50: every 14th column and
/// row), about 2.7 s on a loaded 2-core CPU for a warm checkpoint (docs/gui-research.md).
constexpr int kCoarsePatches = 32;

constexpr const char* kRequestFile = "view.json";       ///< the last request, in the cache
constexpr const char* kRequestFrame = "view-frame.png"; ///< its source picture

/// The ROI sizes are pixels of the picture, as in the reference's scripts, whose 30,50,80 are
/// meant for EPIC-ROI's 1920x1080 stills. Says what that geometry is on the picture at hand,
/// e.g. 7.125,11.875,19 on a 456x256 video frame.
QString scalesToolTip(const QSize& picture)
{
    constexpr double kEpicRoiWidth = 1920;
    const auto scaled = [](double factor) {
        QStringList sizes;
        for (const double s : ml::InferenceGrid{}.scales)
            sizes << QString::number(s * factor, 'g', 6);
        return sizes.join(QLatin1Char(','));
    };
    QString tip = QObject::tr("Square sizes in pixels of the picture (--scales). The reference's "
                              "ROI squares, %1, are for 1920x1080 frames")
                      .arg(scaled(1));
    if (picture.isEmpty() || picture.width() == kEpicRoiWidth)
        return tip + QLatin1Char('.');
    return tip + QObject::tr("; on this %1x%2 picture the same geometry is %3.")
                     .arg(picture.width())
                     .arg(picture.height())
                     .arg(scaled(picture.width() / kEpicRoiWidth));
}

QString fileName(const QString& path)
{
    return QFileInfo(path).fileName();
}

std::string encode(const QString& path)
{
    return QFile::encodeName(path).toStdString();
}

/// The EPIC-ROI positives of a frame's annotation as a map: 1 positive, 0 negative, NaN where
/// the benchmark ignores the pixel (uncertain, hands).
HeatmapImage truthMap(const cv::Mat& raster)
{
    const cv::Mat gt = core::gtLayer(raster, {"1234", 0});
    HeatmapImage map{gt.cols, gt.rows, std::vector<float>(gt.total())};
    constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
    for (int y = 0; y < gt.rows; ++y) {
        const std::uint8_t* row = gt.ptr<std::uint8_t>(y);
        for (int x = 0; x < gt.cols; ++x)
            map.values[std::size_t(y) * std::size_t(gt.cols) + std::size_t(x)] =
                row[x] == core::kGtPositive   ? 1.0f
                : row[x] == core::kGtNegative ? 0.0f
                                              : kNan;
    }
    return map;
}

} // namespace

HeatmapView::HeatmapView(ProjectSession& session, QWidget* parent)
    : QWidget(parent)
    , m_session(session)
    , m_canvas(new HeatmapCanvas(this))
    , m_grasp(new GraspSelector(this))
    , m_checkpoints{new QComboBox(this), new QComboBox(this)}
    , m_kind(new QComboBox(this))
    , m_scales(new QLineEdit(this))
    , m_gridEdit(new QLineEdit(this))
    , m_computeButton(new QPushButton(tr("Compute"), this))
    , m_colormap(new QComboBox(this))
    , m_range(new QComboBox(this))
    , m_compare(new QComboBox(this))
    , m_opacity(new QSlider(Qt::Horizontal, this))
    , m_threshold(new QSlider(Qt::Horizontal, this))
    , m_status(new QLabel(this))
    , m_value(new QLabel(this))
    , m_computer(new HeatmapComputer(*session.jobs(), this))
{
    for (QComboBox* box : m_checkpoints) {
        box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        box->setMinimumContentsLength(12);
    }
    m_checkpoints[0]->setToolTip(tr("ACP checkpoint of map A (the project's ACP models)"));
    m_checkpoints[1]->setToolTip(
        tr("Map B: a second checkpoint, or the EPIC-ROI annotation of this frame"));
    m_kind->addItems({tr("ROI"), tr("Grasps"), tr("Affordances")});
    m_kind->setToolTip(tr("Regions of interaction (§5.7), the 33 grasp maps or ROI × grasp "
                          "(§5.8)"));
    m_scales->setText(QStringLiteral("30,50,80"));
    m_scales->setMaximumWidth(80);
    m_scales->setToolTip(scalesToolTip({}));
    m_gridEdit->setText(QStringLiteral("80x50"));
    m_gridEdit->setMaximumWidth(60);
    m_gridEdit->setToolTip(tr("Squares per row and column of each scale (--grid)"));
    m_computeButton->setToolTip(
        tr("Compute A (and B) for this picture; the coarse preview comes first"));

    auto* openImage = new QPushButton(tr("Image…"), this);
    auto* openA = new QPushButton(tr("Map A…"), this);
    auto* openB = new QPushButton(tr("Map B…"), this);
    openA->setToolTip(tr("A heatmap .npy from `handprobe infer` (H×W or H×W×33) or an 8-bit PNG"));
    openB->setToolTip(tr("A second checkpoint's map, or the EPIC-ROI ground truth PNG"));
    m_colormap->addItems(colormapNames());
    m_range->addItems({tr("Scale 0–1"), tr("Stretch min–max"), tr("Stretch 2–98 %")});
    m_range->setToolTip(tr("Which values the colour map spans: the probabilities 0 to 1, or "
                           "the shown map's range (the colour bar shows it)"));
    m_compare->addItems({tr("A only"), tr("Swipe A | B"), tr("Side by side")});
    m_opacity->setRange(0, 100);
    m_opacity->setValue(60);
    m_opacity->setMinimumWidth(60);
    m_opacity->setMaximumWidth(100);
    m_opacity->setToolTip(tr("Opacity of the overlay"));
    m_threshold->setRange(0, 100);
    m_threshold->setValue(5); // near-zero values stay transparent, so the frame shows
    m_threshold->setMinimumWidth(60);
    m_threshold->setMaximumWidth(100);
    m_threshold->setToolTip(tr("Values below this share of the range are not drawn"));
    m_value->setMinimumWidth(160);
    m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);

    auto* computeBar = new QHBoxLayout;
    computeBar->addWidget(new QLabel(tr("A"), this));
    computeBar->addWidget(m_checkpoints[0], 1);
    computeBar->addWidget(new QLabel(tr("B"), this));
    computeBar->addWidget(m_checkpoints[1], 1);
    computeBar->addWidget(m_kind);
    computeBar->addWidget(new QLabel(tr("Scales"), this));
    computeBar->addWidget(m_scales);
    computeBar->addWidget(new QLabel(tr("Grid"), this));
    computeBar->addWidget(m_gridEdit);
    computeBar->addWidget(m_computeButton);
    auto* bar = new QHBoxLayout;
    bar->addWidget(openImage);
    bar->addWidget(openA);
    bar->addWidget(openB);
    // The longest grasp name would take the sliders' room at 1280 px; the popup shows it whole.
    m_grasp->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    m_grasp->setMinimumContentsLength(14);
    m_grasp->setMaximumWidth(240);
    bar->addWidget(m_grasp);
    bar->addWidget(m_colormap);
    bar->addWidget(m_range);
    bar->addWidget(m_compare);
    bar->addWidget(new QLabel(tr("Opacity"), this));
    bar->addWidget(m_opacity);
    bar->addWidget(new QLabel(tr("Threshold"), this));
    bar->addWidget(m_threshold);
    bar->addStretch(1);
    auto* footer = new QHBoxLayout;
    footer->addWidget(m_status, 1);
    footer->addWidget(m_value);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(computeBar);
    layout->addLayout(bar);
    layout->addWidget(m_canvas, 1);
    layout->addLayout(footer);

    const auto choose = [this](int layer) {
        const QString file = QFileDialog::getOpenFileName(this, tr("Open heatmap"), QString(),
                                                          tr("Heatmaps (*.npy *.png)"));
        QString error;
        if (!file.isEmpty() && !openMap(layer, file, &error))
            setStatus(error);
    };
    connect(openA, &QPushButton::clicked, this, [choose] { choose(0); });
    connect(openB, &QPushButton::clicked, this, [choose] { choose(1); });
    connect(openImage, &QPushButton::clicked, this, [this] {
        const QString file = QFileDialog::getOpenFileName(this, tr("Open image"), QString(),
                                                          tr("Images (*.png *.jpg *.jpeg)"));
        QString error;
        if (!file.isEmpty() && !this->openImage(file, &error))
            setStatus(error);
    });
    for (int layer = 0; layer < 2; ++layer) {
        QComboBox* box = m_checkpoints[std::size_t(layer)];
        connect(box, &QComboBox::activated, this, [this, box, layer](int index) {
            if (box->itemData(index, kEntryRole).toInt() != kBrowse)
                return;
            const QString file = QFileDialog::getOpenFileName(
                this, tr("ACP checkpoint"), QString(), tr("Checkpoints (*.pth *.pt);;All (*)"));
            if (file.isEmpty())
                box->setCurrentIndex(0);
            else
                setCheckpoint(layer, file);
        });
    }
    connect(m_kind, &QComboBox::currentIndexChanged, this, [this](int kind) {
        // The reference's grids: §5.7 for ROI, §5.8 (inference_YCB) for grasps.
        const bool roi = kind == int(ml::HeatmapKind::Roi);
        m_scales->setText(roi ? QStringLiteral("30,50,80") : QStringLiteral("80"));
        m_gridEdit->setText(roi ? QStringLiteral("80x50") : QStringLiteral("40x40"));
    });
    connect(m_computeButton, &QPushButton::clicked, this, [this] {
        if (m_computer->busy())
            cancel();
        else
            compute();
    });
    connect(m_computer, &HeatmapComputer::updated, this, &HeatmapView::onUpdated);
    connect(m_computer, &HeatmapComputer::finished, this, &HeatmapView::onFinished);
    connect(m_grasp, &GraspSelector::graspChanged, this, &HeatmapView::showChannel);
    connect(m_colormap, &QComboBox::currentIndexChanged, this, &HeatmapView::applyStyle);
    connect(m_range, &QComboBox::currentIndexChanged, this, [this](int index) {
        m_canvas->setStretch(Stretch(std::clamp(index, 0, int(Stretch::Percentiles))));
    });
    connect(m_opacity, &QSlider::valueChanged, this, &HeatmapView::applyStyle);
    connect(m_threshold, &QSlider::valueChanged, this, &HeatmapView::applyStyle);
    connect(m_compare, &QComboBox::currentIndexChanged, this,
            [this](int index) { m_canvas->setCompare(HeatmapCanvas::Compare(index)); });
    connect(m_canvas, &HeatmapCanvas::hovered, this, [this](QPointF p, int layer, double value) {
        const QString side = layer ? QStringLiteral("B") : QStringLiteral("A");
        m_value->setText(std::isnan(value)
                             ? tr("(%1, %2) %3: no value").arg(int(p.x())).arg(int(p.y())).arg(side)
                             : tr("(%1, %2) %3: %4")
                                   .arg(int(p.x()))
                                   .arg(int(p.y()))
                                   .arg(side)
                                   .arg(value, 0, 'f', 3));
    });
    connect(&m_session, &ProjectSession::projectOpened, this, [this] {
        reloadCheckpoints();
        m_savedRequest.clear();
        m_restorePending = true;
        if (isVisible())
            restoreRequest();
    });
    connect(&m_session, &ProjectSession::projectAboutToClose, this, &HeatmapView::cancel);
    connect(&m_session, &ProjectSession::projectClosed, this, &HeatmapView::reloadCheckpoints);
    connect(&m_session, &ProjectSession::dataChanged, this, [this](const QString& what) {
        if (what == QLatin1String("models"))
            reloadCheckpoints();
    });
    reloadCheckpoints();
    applyStyle();
    setStatus(tr("Pick a frame in the browser (H) or open an image, choose a checkpoint, "
                 "Compute."));
}

HeatmapView::~HeatmapView() = default;

void HeatmapView::showEvent(QShowEvent* event)
{
    QWidget::showEvent(event);
    if (m_restorePending)
        restoreRequest();
}

void HeatmapView::reloadCheckpoints()
{
    for (int layer = 0; layer < 2; ++layer) {
        QComboBox* box = m_checkpoints[std::size_t(layer)];
        const QString current = checkpoint(layer);
        const int entry = box->currentData(kEntryRole).toInt();
        const QSignalBlocker block(box);
        box->clear();
        if (layer == 1) {
            box->addItem(tr("(none)"));
            box->setItemData(0, kNone, kEntryRole);
            box->addItem(tr("EPIC-ROI truth"));
            box->setItemData(1, kTruth, kEntryRole);
        }
        if (db::Project* project = m_session.project()) {
            db::Statement rows = project->connection().prepare(
                "SELECT name, path, epoch FROM models WHERE kind = 'acp' ORDER BY id DESC");
            while (rows.step()) {
                const QString path =
                    QString::fromStdString(project->resolvePath(rows.columnText(1)).string());
                const auto epoch = rows.columnOptionalInt(2);
                box->addItem(epoch ? tr("%1 (epoch %2)")
                                         .arg(QString::fromStdString(rows.columnText(0)))
                                         .arg(*epoch)
                                   : QString::fromStdString(rows.columnText(0)));
                box->setItemData(box->count() - 1, path, kPathRole);
                box->setItemData(box->count() - 1, path, Qt::ToolTipRole);
                box->setItemData(box->count() - 1, kCheckpoint, kEntryRole);
            }
        }
        box->addItem(tr("Browse…"));
        box->setItemData(box->count() - 1, kBrowse, kEntryRole);
        if (!current.isEmpty())
            setCheckpoint(layer, current);
        else if (layer == 1 && entry == kTruth)
            box->setCurrentIndex(1);
    }
}

void HeatmapView::setCheckpoint(int layer, const QString& path)
{
    QComboBox* box = m_checkpoints[std::size_t(layer & 1)];
    const QString absolute = QFileInfo(path).absoluteFilePath();
    int index = box->findData(absolute, kPathRole);
    if (index < 0) {
        index = box->count() - 1; // before "Browse…"
        box->insertItem(index, fileName(absolute));
        box->setItemData(index, absolute, kPathRole);
        box->setItemData(index, absolute, Qt::ToolTipRole);
        box->setItemData(index, kCheckpoint, kEntryRole);
    }
    box->setCurrentIndex(index);
}

QString HeatmapView::checkpoint(int layer) const
{
    const QComboBox* box = m_checkpoints[std::size_t(layer & 1)];
    return box->currentData(kEntryRole).toInt() == kCheckpoint
               ? box->currentData(kPathRole).toString()
               : QString();
}

void HeatmapView::setSecond(Second second)
{
    QComboBox* box = m_checkpoints[1];
    if (second == Second::None)
        box->setCurrentIndex(0);
    else if (second == Second::EpicRoiTruth)
        box->setCurrentIndex(1);
    else if (box->currentData(kEntryRole).toInt() != kCheckpoint && box->count() > 3)
        box->setCurrentIndex(2);
}

HeatmapView::Second HeatmapView::second() const
{
    switch (m_checkpoints[1]->currentData(kEntryRole).toInt()) {
    case kCheckpoint:
        return Second::Checkpoint;
    case kTruth:
        return Second::EpicRoiTruth;
    default:
        return Second::None;
    }
}

void HeatmapView::setSource(Source source)
{
    cancel();
    m_source = std::move(source);
    m_canvas->setFrame(m_source.frame);
    m_scales->setToolTip(scalesToolTip(m_source.frame.size()));
    for (int layer = 0; layer < 2; ++layer)
        setMap(layer, {}, {});
    setStatus(m_source.caption);
}

bool HeatmapView::openImage(const QString& path, QString* error)
{
    QImageReader reader(path);
    const QImage image = reader.read();
    if (image.isNull()) {
        if (error)
            *error = QStringLiteral("%1: %2").arg(path, reader.errorString());
        return false;
    }
    // The cache id names the file's version, so an edited image is computed anew.
    const QFileInfo info(path);
    setSource({image,
               QStringLiteral("file:%1:%2:%3")
                   .arg(info.absoluteFilePath())
                   .arg(info.size())
                   .arg(info.lastModified().toMSecsSinceEpoch()),
               info.fileName(),
               {},
               -1});
    return true;
}

void HeatmapView::setSourceFrame(const QImage& frame, const QString& videoCode, qint64 frameNumber)
{
    setSource({frame, QStringLiteral("%1:%2").arg(videoCode).arg(frameNumber),
               tr("%1 frame %2").arg(videoCode).arg(frameNumber), videoCode, frameNumber});
}

bool HeatmapView::compute()
{
    if (m_source.frame.isNull()) {
        setStatus(tr("No picture: pick a frame in the browser (H) or open an image."));
        return false;
    }
    const QString first = checkpoint(0);
    if (first.isEmpty()) {
        setStatus(tr("Choose the ACP checkpoint of map A."));
        return false;
    }
    ml::HeatmapSettings settings;
    settings.kind = ml::HeatmapKind(std::clamp(m_kind->currentIndex(), 0, 2));
    settings.coarsePatches = kCoarsePatches;
    try {
        settings.grid.scales = ml::parseScales(m_scales->text().toStdString());
        ml::parseGrid(m_gridEdit->text().toStdString(), settings.grid.columns, settings.grid.rows);
        settings.grid.validate();
    } catch (const std::exception& e) {
        setStatus(QString::fromUtf8(e.what()));
        return false;
    }
    const db::Project* project = m_session.project();
    const QString cacheDir =
        project ? QString::fromStdString((project->dataDir() / "heatmaps").string()) : QString();
    HeatmapRequest request{first, m_source.frame, m_source.frameId, settings, cacheDir, {}};
    try {
        request.handMask = handMask();
    } catch (const std::exception& e) {
        setStatus(QString::fromUtf8(e.what()));
        return false;
    }
    switch (second()) {
    case Second::Checkpoint:
        m_computer->start(0, request);
        request.checkpoint = checkpoint(1);
        m_computer->start(1, std::move(request));
        break;
    case Second::EpicRoiTruth:
        m_computer->start(0, std::move(request));
        showEpicRoiTruth();
        break;
    case Second::None:
        m_computer->start(0, std::move(request));
        setMap(1, {}, {});
        break;
    }
    setStatus(tr("Computing %1 on %2…").arg(m_kind->currentText(), m_source.caption));
    refreshBusy();
    return true;
}

void HeatmapView::cancel()
{
    m_computer->cancel(0);
    m_computer->cancel(1);
    refreshBusy();
}

std::string HeatmapView::epicName() const
{
    return core::roiFrameName(m_source.videoCode.toStdString(), m_source.frameNumber);
}

cv::Mat HeatmapView::handMask() const
{
    db::Project* project = m_session.project();
    if (!project || m_source.frame.isNull())
        return {};
    return db::storedHandMask(project->connection(), m_source.videoCode.toStdString(),
                              m_source.frameNumber,
                              {m_source.frame.width(), m_source.frame.height()});
}

bool HeatmapView::showEpicRoiTruth()
{
    db::Project* project = m_session.project();
    if (!project || m_source.videoCode.isEmpty()) {
        setMap(1, {}, {});
        setStatus(tr("EPIC-ROI truth needs a project video frame."));
        return false;
    }
    const std::string name = epicName();
    try {
        db::RoiRepository roi(project->connection());
        const std::optional<db::RoiFrameRecord> frame = roi.frameByName(name);
        if (!frame) {
            setMap(1, {}, {});
            setStatus(tr("No EPIC-ROI annotation of %1 in the project.")
                          .arg(QString::fromStdString(name)));
            return false;
        }
        setMap(1, {truthMap(roi.composedRaster(*frame))}, tr("EPIC-ROI truth"));
        return true;
    } catch (const std::exception& e) {
        setMap(1, {}, {});
        setStatus(QString::fromUtf8(e.what()));
        return false;
    }
}

void HeatmapView::onUpdated(int layer, const HeatmapDelivery& d)
{
    const QString name = fileName(checkpoint(layer));
    const QString caption =
        d.final ? (d.fromCache ? tr("%1 · %2 (cached)").arg(name, m_kind->currentText())
                               : tr("%1 · %2 · %3 s")
                                     .arg(name, m_kind->currentText())
                                     .arg(d.seconds, 0, 'f', 1))
                : tr("%1 · preview %2/%3 · %4 % covered")
                      .arg(name)
                      .arg(d.pass + 1)
                      .arg(d.passes)
                      .arg(int(std::lround(100 * d.coverage)));
    setMap(layer, d.channels, caption);
    Q_EMIT mapShown(layer, d.pass, d.final, d.fromCache);
}

void HeatmapView::onFinished(int layer, const JobOutcome& outcome)
{
    refreshBusy();
    switch (outcome.status) {
    case JobOutcome::Status::Failed:
        setStatus(outcome.message);
        break;
    case JobOutcome::Status::Canceled:
        setStatus(tr("Cancelled; nothing was cached."));
        break;
    case JobOutcome::Status::Succeeded:
        if (layer == 0) {
            setStatus(tr("%1 of %2").arg(m_kind->currentText(), m_source.caption));
            saveRequest();
        }
        break;
    }
}

void HeatmapView::refreshBusy()
{
    const bool busy = m_computer->busy();
    setProperty("hpLoading", busy);
    m_computeButton->setText(busy ? tr("Cancel") : tr("Compute"));
}

std::string HeatmapView::requestText() const
{
    const nlohmann::json j{
        {"checkpoint", encode(checkpoint(0))},        {"second", int(second())},
        {"second_checkpoint", encode(checkpoint(1))}, {"kind", m_kind->currentIndex()},
        {"scales", m_scales->text().toStdString()},   {"grid", m_gridEdit->text().toStdString()},
        {"frame_id", m_source.frameId.toStdString()}, {"caption", m_source.caption.toStdString()},
        {"video", m_source.videoCode.toStdString()},  {"frame", m_source.frameNumber}};
    return j.dump(2);
}

void HeatmapView::saveRequest()
{
    const db::Project* project = m_session.project();
    if (!project || m_source.frame.isNull())
        return;
    // A repeated request (a restored cache hit above all) is on disk already.
    std::string text = requestText();
    if (text == m_savedRequest)
        return;
    m_savedRequest = text;
    m_saver.save(project->dataDir() / "heatmaps", kRequestFile, std::move(text), kRequestFrame,
                 m_source.frame);
}

void HeatmapView::restoreRequest()
{
    m_restorePending = false;
    m_savedRequest.clear();
    const db::Project* project = m_session.project();
    if (!project)
        return;
    const fs::path dir = project->dataDir() / "heatmaps";
    if (!fs::exists(dir / kRequestFile))
        return;
    try {
        const nlohmann::json j = nlohmann::json::parse(core::readFile(dir / kRequestFile));
        const QImage frame(QString::fromStdString((dir / kRequestFrame).string()));
        const QString first = QFile::decodeName(j.at("checkpoint").get<std::string>().c_str());
        if (frame.isNull() || !QFileInfo::exists(first))
            return;
        setSource({frame, QString::fromStdString(j.at("frame_id").get<std::string>()),
                   QString::fromStdString(j.at("caption").get<std::string>()),
                   QString::fromStdString(j.at("video").get<std::string>()),
                   j.at("frame").get<qint64>()});
        setCheckpoint(0, first);
        const QString other =
            QFile::decodeName(j.value("second_checkpoint", std::string()).c_str());
        const auto kind = Second(j.value("second", 0));
        if (kind == Second::Checkpoint && QFileInfo::exists(other))
            setCheckpoint(1, other);
        else
            setSecond(kind == Second::EpicRoiTruth ? kind : Second::None);
        m_kind->setCurrentIndex(std::clamp(j.value("kind", 0), 0, 2));
        m_scales->setText(QString::fromStdString(j.value("scales", std::string("30,50,80"))));
        m_gridEdit->setText(QString::fromStdString(j.value("grid", std::string("80x50"))));
        m_savedRequest = requestText();
        compute();
    } catch (const std::exception& e) {
        setStatus(tr("%1: %2").arg(QString::fromStdString((dir / kRequestFile).string()),
                                   QString::fromUtf8(e.what())));
    }
}

bool HeatmapView::openMap(int layer, const QString& path, QString* error)
{
    std::vector<HeatmapImage> channels;
    const QString caption = fileName(path);
    try {
        if (path.endsWith(QLatin1String(".png"), Qt::CaseInsensitive)) {
            const QImage grey = QImage(path).convertToFormat(QImage::Format_Grayscale8);
            if (grey.isNull())
                throw std::runtime_error(
                    QStringLiteral("%1: not a readable PNG").arg(path).toStdString());
            HeatmapImage h{grey.width(), grey.height(), {}};
            h.values.reserve(std::size_t(h.width) * std::size_t(h.height));
            for (int y = 0; y < h.height; ++y)
                for (int x = 0; x < h.width; ++x)
                    h.values.push_back(grey.constScanLine(y)[x] / 255.0f);
            channels.push_back(std::move(h));
        } else {
            const core::NdArray a = core::readNpy(encode(path));
            if ((a.shape.size() != 2 && a.shape.size() != 3) || a.dtype != core::DType::Float32)
                throw std::runtime_error(QStringLiteral("%1: expected float32 H×W or H×W×C, got %2")
                                             .arg(path, QString::fromStdString(a.shapeText()))
                                             .toStdString());
            const int h = int(a.shape[0]), w = int(a.shape[1]);
            const int c = a.shape.size() == 3 ? int(a.shape[2]) : 1;
            const auto v = a.values<float>();
            channels = heatmapPlanes(std::vector<float>(v.begin(), v.end()), w, h, c);
        }
    } catch (const std::exception& e) {
        if (error)
            *error = QString::fromUtf8(e.what());
        return false;
    }
    setMap(layer, std::move(channels), caption);
    return true;
}

void HeatmapView::setMap(int layer, std::vector<HeatmapImage> channels, const QString& caption)
{
    m_maps[std::size_t(layer)] = std::move(channels);
    m_captions[std::size_t(layer)] = caption;
    showChannel();
}

void HeatmapView::showChannel()
{
    // Maps have one channel (ROI), 33 (grasps g at g - 1, from `handprobe infer`) or 34
    // (computed here: the ROI map, then grasp g at g).
    const int grasp = m_grasp->grasp();
    for (int layer = 0; layer < 2; ++layer) {
        const auto& maps = m_maps[std::size_t(layer)];
        const std::size_t channel = maps.size() == std::size_t(ml::kGraspCount) + 1
                                        ? std::size_t(grasp)
                                    : maps.size() > 1 ? std::size_t(std::max(0, grasp - 1))
                                                      : 0;
        m_canvas->setHeatmap(layer, channel < maps.size() ? maps[channel] : HeatmapImage{},
                             m_captions[std::size_t(layer)]);
    }
}

void HeatmapView::applyStyle()
{
    OverlayStyle style;
    style.colormap = parseColormap(m_colormap->currentText()).value_or(Colormap::Viridis);
    style.opacity = m_opacity->value() / 100.0;
    style.threshold = m_threshold->value() / 100.0;
    m_canvas->setOverlayStyle(style);
}

void HeatmapView::setStatus(const QString& text)
{
    m_status->setText(text);
}

QString HeatmapView::status() const
{
    return m_status->text();
}

} // namespace hp::ui
