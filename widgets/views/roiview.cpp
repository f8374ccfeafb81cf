// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/views/roiview.h"

#include "core/base/error.h"
#include "db/project.h"
#include "db/roirepository.h"
#include "widgets/commands/annotationstore.h"
#include "widgets/commands/regioncommands.h"
#include "widgets/common/projectsession.h"
#include "widgets/roi/regionlist.h"
#include "widgets/roi/roicanvas.h"
#include "widgets/states/cropimagesource.h"

#include <QAction>
#include <QButtonGroup>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QSlider>
#include <QSplitter>
#include <QToolButton>
#include <QUndoStack>
#include <QUndoView>
#include <QVBoxLayout>

namespace hp::ui {
namespace {

/// Undo merge key of width/category/action changes of one region.
constexpr int kPropertyMergeKey = 0x524f49;

struct ToolSpec {
    RoiCanvas::Tool tool;
    const char* label;
    const char* key;
};
constexpr ToolSpec kTools[] = {
    {RoiCanvas::Tool::Select, "Select", "V"},     {RoiCanvas::Tool::Polygon, "Polygon", "P"},
    {RoiCanvas::Tool::Polyline, "Polyline", "L"}, {RoiCanvas::Tool::Brush, "Brush", "B"},
    {RoiCanvas::Tool::Eraser, "Eraser", "E"},     {RoiCanvas::Tool::Hand, "Hand/arm", "H"},
};

QString qtext(std::string_view s)
{
    return QString::fromUtf8(s.data(), qsizetype(s.size()));
}

} // namespace

RoiView::RoiView(ProjectSession& session, QWidget* parent)
    : QWidget(parent)
    , m_session(session)
    , m_stack(new QUndoStack(this))
    , m_canvas(new RoiCanvas(this))
    , m_regions(new RegionList(this))
    , m_frames(new QListWidget(this))
    , m_history(new QUndoView(m_stack, this))
    , m_tools(new QButtonGroup(this))
    , m_categoryBox(new QComboBox(this))
    , m_action(new QComboBox(this))
    , m_layer(new QComboBox(this))
    , m_width(new QDoubleSpinBox(this))
    , m_opacity(new QSlider(Qt::Horizontal, this))
    , m_status(new QLabel(this))
{
    auto* bar = new QHBoxLayout;
    for (const ToolSpec& t : kTools) {
        auto* b = new QToolButton(this);
        b->setText(QStringLiteral("%1 [%2]").arg(tr(t.label), QLatin1String(t.key)));
        b->setCheckable(true);
        b->setShortcut(QKeySequence(QLatin1String(t.key)));
        b->setFocusPolicy(Qt::NoFocus);
        m_tools->addButton(b, int(t.tool));
        bar->addWidget(b);
    }
    m_tools->button(int(RoiCanvas::Tool::Polygon))->setChecked(true);
    for (int c = 1; c <= core::kRoiCategoryCount; ++c) {
        m_categoryBox->addItem(QStringLiteral("%1 %2").arg(c).arg(qtext(core::roiCategoryName(c))),
                               c);
        auto* pick = new QAction(this);
        pick->setShortcut(QKeySequence(QString::number(c)));
        pick->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        connect(pick, &QAction::triggered, this,
                [this, c] { m_categoryBox->setCurrentIndex(c - 1); });
        addAction(pick);
    }
    m_action->addItem(tr("(no action)"), QString());
    m_layer->addItem(tr("All layers"), QString());
    for (const std::string_view a : core::kRoiActions) {
        m_action->addItem(qtext(a), qtext(a));
        m_layer->addItem(tr("Layer: %1").arg(qtext(a)), qtext(a));
    }
    m_width->setRange(1, core::kRoiMaxWidth);
    m_width->setDecimals(0);
    m_width->setValue(core::kRoiDefaultStripWidth);
    m_width->setSuffix(tr(" px"));
    m_width->setToolTip(tr("Polyline and brush width (the EPIC-ROI strips are 25 px)"));
    m_opacity->setRange(0, 100);
    m_opacity->setValue(45);
    m_opacity->setMaximumWidth(100);
    m_opacity->setToolTip(tr("Region opacity"));
    bar->addSpacing(8);
    bar->addWidget(m_categoryBox);
    bar->addWidget(m_action);
    bar->addWidget(m_width);
    bar->addWidget(m_layer);
    bar->addWidget(new QLabel(tr("Opacity"), this));
    bar->addWidget(m_opacity);
    bar->addStretch(1);
    auto* undo = m_stack->createUndoAction(this, tr("Undo"));
    undo->setShortcut(QKeySequence::Undo);
    undo->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    auto* redo = m_stack->createRedoAction(this, tr("Redo"));
    redo->setShortcuts({QKeySequence(QStringLiteral("Ctrl+Shift+Z")), QKeySequence::Redo});
    redo->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    addAction(undo);
    addAction(redo);
    for (QAction* a : {undo, redo}) {
        auto* b = new QToolButton(this);
        b->setDefaultAction(a);
        bar->addWidget(b);
    }

    auto* side = new QSplitter(Qt::Vertical, this);
    auto* framesBox = new QWidget(side);
    auto* framesLayout = new QVBoxLayout(framesBox);
    framesLayout->setContentsMargins(0, 0, 0, 0);
    framesLayout->addWidget(new QLabel(tr("Frames"), framesBox));
    framesLayout->addWidget(m_frames);
    auto* regionsBox = new QWidget(side);
    auto* regionsLayout = new QVBoxLayout(regionsBox);
    regionsLayout->setContentsMargins(0, 0, 0, 0);
    regionsLayout->addWidget(new QLabel(tr("Regions"), regionsBox));
    regionsLayout->addWidget(m_regions);
    auto* historyBox = new QWidget(side);
    auto* historyLayout = new QVBoxLayout(historyBox);
    historyLayout->setContentsMargins(0, 0, 0, 0);
    historyLayout->addWidget(new QLabel(tr("History"), historyBox));
    historyLayout->addWidget(m_history);
    m_history->setEmptyLabel(tr("<opened>"));
    side->addWidget(framesBox);
    side->addWidget(regionsBox);
    side->addWidget(historyBox);

    auto* split = new QSplitter(this);
    split->addWidget(m_canvas);
    split->addWidget(side);
    split->setStretchFactor(0, 5);
    split->setStretchFactor(1, 1);
    // Wide enough for a frame entry without eliding ("P01_11 #32617  12 regions, masks").
    side->setMinimumWidth(m_frames->fontMetrics().horizontalAdvance(
                              QStringLiteral("P01_11 #0000000  00 regions, masks")) +
                          40);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(bar);
    layout->addWidget(split, 1);
    m_status->setStyleSheet(QStringLiteral("color: gray;"));
    m_status->setText(tr("Click vertices; close on the first vertex, double click or Return. "
                         "Wheel zooms, middle button or Space+drag pans, F fits."));
    layout->addWidget(m_status);

    connect(m_tools, &QButtonGroup::idClicked, this, [this](int id) {
        m_canvas->setTool(RoiCanvas::Tool(id));
        m_canvas->setFocus();
    });
    connect(m_categoryBox, &QComboBox::currentIndexChanged, this, [this] {
        m_canvas->setCategory(m_categoryBox->currentData().toInt());
        onRegionProperty();
    });
    connect(m_action, &QComboBox::currentIndexChanged, this, [this] {
        m_canvas->setAction(m_action->currentData().toString());
        onRegionProperty();
    });
    connect(m_width, &QDoubleSpinBox::valueChanged, this, [this](double w) {
        m_canvas->setStrokeWidth(w);
        onRegionProperty();
    });
    connect(m_layer, &QComboBox::currentIndexChanged, this,
            [this] { m_canvas->setLayer(m_layer->currentData().toString()); });
    connect(m_opacity, &QSlider::valueChanged, this,
            [this](int v) { m_canvas->setOpacity(v / 100.0); });
    connect(m_canvas, &RoiCanvas::regionDrawn, this, &RoiView::onDrawn);
    connect(m_canvas, &RoiCanvas::regionEdited, this, &RoiView::onEdited);
    connect(m_canvas, &RoiCanvas::regionDeleted, this, &RoiView::onDeleted);
    connect(m_canvas, &RoiCanvas::selectionChanged, this, [this](int index) {
        m_regions->selectRegion(index);
        showSelected();
    });
    connect(m_regions, &RegionList::regionSelected, this, [this](int index) {
        m_canvas->setSelectedRegion(index);
        showSelected();
    });
    connect(m_frames, &QListWidget::currentRowChanged, this, [this](int row) {
        if (row >= 0)
            openFrame(m_frames->item(row)->data(Qt::UserRole).toLongLong());
    });
    connect(&m_session, &ProjectSession::projectOpened, this, &RoiView::onProjectOpened);
    connect(&m_session, &ProjectSession::projectClosed, this, &RoiView::onProjectClosed);
    connect(&m_session, &ProjectSession::dataChanged, this, [this](const QString& what) {
        if (what == QLatin1String("regions"))
            reloadFrames();
    });
    if (m_session.project())
        onProjectOpened();
}

RoiView::~RoiView() = default;

void RoiView::onProjectClosed()
{
    m_stack->clear();
    delete m_store;
    m_store = nullptr;
    m_frames->clear();
    m_frame = {};
    m_stored.clear();
    m_canvas->setRegions({});
    m_regions->setRegions({});
}

void RoiView::onProjectOpened()
{
    onProjectClosed();
    m_store = new AnnotationStore(m_session.project()->connection(), this);
    connect(m_store, &AnnotationStore::regionsChanged, this, [this](qint64 frame) {
        if (frame == m_frame.id)
            reloadRegions();
    });
    connect(m_store, &AnnotationStore::editFailed, this, [this](const QString& message) {
        QMessageBox::warning(this, tr("Edit not saved"), message);
    });
    reloadFrames();
}

void RoiView::reloadFrames()
{
    if (!m_session.project())
        return;
    db::RoiRepository repo(m_session.project()->connection());
    const auto counts = repo.annotationCounts();
    const QSignalBlocker block(m_frames);
    const qint64 current = m_frame.id;
    m_frames->clear();
    for (const db::RoiFrameRecord& f : repo.frames()) {
        const auto c = counts.find(f.id);
        // Short enough for the side panel: video and frame number, then what the frame holds.
        auto* item = new QListWidgetItem(
            QStringLiteral("%1 #%2  %3%4")
                .arg(QString::fromStdString(f.videoCode))
                .arg(f.frameNumber)
                .arg(regionCount(c == counts.end() ? 0 : c->second.first))
                .arg(c != counts.end() && c->second.second ? tr(", masks") : QString()));
        item->setToolTip(QString::fromStdString(f.name));
        item->setData(Qt::UserRole, qint64(f.id));
        m_frames->addItem(item);
        if (f.id == current)
            m_frames->setCurrentItem(item);
    }
    if (!current && m_frames->count()) {
        m_frames->setCurrentRow(0);
        openFrame(m_frames->item(0)->data(Qt::UserRole).toLongLong());
    }
}

QString RoiView::regionCount(int n)
{
    return n == 1 ? tr("1 region") : tr("%1 regions").arg(n);
}

bool RoiView::openFrame(qint64 frameId)
{
    if (!m_session.project())
        return false;
    db::Project& project = *m_session.project();
    const auto frame = db::RoiRepository(project.connection()).frame(frameId);
    if (!frame)
        return false;
    m_frame = *frame;
    QImage image;
    if (!m_frame.imagePath.empty())
        image = QImage(QString::fromStdString(project.resolvePath(m_frame.imagePath).string()));
    if (image.isNull())
        image = CropImageSource(project).frame(m_frame.videoCode, m_frame.frameNumber);
    m_canvas->setFrame(image, QSize(m_frame.width, m_frame.height));
    try {
        m_canvas->setImportedMasks(
            importedRasterOverlay(db::RoiRepository(project.connection()).importedRaster(frameId)));
    } catch (const core::Error& e) {
        m_status->setText(QString::fromUtf8(e.what())); // a damaged layer: say so, still edit
    }
    reloadRegions();
    return true;
}

void RoiView::reloadRegions()
{
    m_stored = m_frame.id && m_session.project()
                   ? db::RoiRepository(m_session.project()->connection()).regions(m_frame.id)
                   : std::vector<db::RoiRegionRecord>();
    std::vector<core::RoiRegion> regions;
    for (const db::RoiRegionRecord& r : m_stored)
        regions.push_back(r.region);
    m_canvas->setRegions(regions);
    m_regions->setRegions(regions);
    m_regions->selectRegion(m_canvas->selectedRegion());
}

void RoiView::onDrawn(const core::RoiRegion& region)
{
    if (!m_store || !m_frame.id)
        return;
    try {
        core::validateRoiRegion(region, "region");
    } catch (const std::exception& e) {
        m_status->setText(QString::fromUtf8(e.what()));
        return;
    }
    m_stack->push(
        new RegionEditCommand(*m_store, {regionedits::add(m_frame.id, region)},
                              tr("Draw %1").arg(qtext(core::roiShapeName(region.shape)))));
}

void RoiView::onEdited(int index, const core::RoiRegion& region)
{
    if (!m_store || index < 0 || index >= int(m_stored.size()))
        return;
    try {
        core::validateRoiRegion(region, "region");
    } catch (const std::exception& e) {
        m_status->setText(QString::fromUtf8(e.what()));
        reloadRegions();
        return;
    }
    m_stack->push(new RegionEditCommand(
        *m_store, {regionedits::replace(m_stored[std::size_t(index)], region)},
        tr("Edit region #%1").arg(index + 1)));
}

void RoiView::onDeleted(int index)
{
    if (!m_store || index < 0 || index >= int(m_stored.size()))
        return;
    m_canvas->setSelectedRegion(-1);
    m_stack->push(new RegionEditCommand(*m_store,
                                        {regionedits::remove(m_stored[std::size_t(index)])},
                                        tr("Delete region #%1").arg(index + 1)));
}

void RoiView::showSelected()
{
    const int index = m_canvas->selectedRegion();
    if (index < 0 || index >= int(m_stored.size()))
        return;
    // The controls show the region's attributes; that is not an edit of it.
    const core::RoiRegion& r = m_stored[std::size_t(index)].region;
    m_syncing = true;
    if (r.category >= 1)
        m_categoryBox->setCurrentIndex(r.category - 1);
    m_action->setCurrentIndex(std::max(0, m_action->findData(QString::fromStdString(r.action))));
    if (r.shape == core::RoiShape::Polyline || r.shape == core::RoiShape::Brush)
        m_width->setValue(r.width);
    m_syncing = false;
}

void RoiView::onRegionProperty()
{
    const int index = m_canvas->selectedRegion();
    if (m_syncing || !m_store || index < 0 || index >= int(m_stored.size()))
        return;
    const db::RoiRegionRecord& before = m_stored[std::size_t(index)];
    core::RoiRegion after = before.region;
    if (after.shape != core::RoiShape::Hand) {
        after.category = m_canvas->category();
        after.action = m_action->currentData().toString().toStdString();
    }
    if (after.shape == core::RoiShape::Polyline || after.shape == core::RoiShape::Brush)
        after.width = m_canvas->strokeWidth();
    if (after == before.region)
        return;
    m_stack->push(new RegionEditCommand(*m_store, {regionedits::replace(before, after)},
                                        tr("Change region #%1").arg(index + 1), kPropertyMergeKey));
}

} // namespace hp::ui
