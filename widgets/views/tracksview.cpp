// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/views/tracksview.h"

#include "core/base/feedback.h"
#include "core/video/scrubproxy.h"
#include "db/connection.h"
#include "db/project.h"
#include "db/videorepository.h"
#include "widgets/common/projectsession.h"
#include "widgets/plots/trackplot.h"
#include "widgets/tracks/trackanalysis.h"
#include "widgets/tracks/trackfilmstrip.h"
#include "widgets/tracks/trackloader.h"
#include "widgets/tracks/tracktablemodel.h"
#include "widgets/video/annotationloader.h"
#include "widgets/video/loaderpool.h"
#include "widgets/video/playbackcontroller.h"
#include "widgets/video/videoannotations.h"
#include "widgets/video/videoplayer.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFutureWatcher>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QSpinBox>
#include <QSplitter>
#include <QTableView>
#include <QVBoxLayout>
#include <QtConcurrent>

namespace hp::ui {

TracksView::TracksView(ProjectSession& session, QWidget* parent)
    : QWidget(parent)
    , m_session(session)
    , m_model(new TrackTableModel(this))
    , m_proxy(new TrackFilterProxy(this))
    , m_table(new QTableView(this))
    , m_videoFilter(new QComboBox(this))
    , m_minLength(new QSpinBox(this))
    , m_handsOnly(new QCheckBox(tr("With hand"), this))
    , m_search(new QLineEdit(this))
    , m_count(new QLabel(this))
    , m_trackTitle(new QLabel(this))
    , m_player(new VideoPlayer(/*withTimeline=*/false, this))
    , m_filmstrip(new TrackFilmstrip(this))
    , m_plot(new TrackPlot(this))
{
    m_proxy->setSourceModel(m_model);

    // Left: filters over the table.
    auto* left = new QWidget(this);
    auto* leftLayout = new QVBoxLayout(left);
    leftLayout->setContentsMargins(6, 6, 0, 4);
    auto* filters = new QHBoxLayout;
    m_videoFilter->setObjectName(QStringLiteral("trackVideoFilter"));
    m_videoFilter->setMinimumContentsLength(8);
    m_videoFilter->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    m_minLength->setObjectName(QStringLiteral("trackMinLength"));
    m_minLength->setRange(0, 1000000);
    m_minLength->setPrefix(tr("≥ "));
    m_minLength->setSuffix(tr(" frames"));
    m_minLength->setToolTip(tr("Minimum track length (entries)"));
    m_minLength->setKeyboardTracking(false);
    m_handsOnly->setObjectName(QStringLiteral("trackHandsOnly"));
    m_handsOnly->setToolTip(tr("Only tracks with at least one sampled crop with a hand"));
    m_search->setObjectName(QStringLiteral("trackSearch"));
    m_search->setPlaceholderText(tr("Search video or #track"));
    m_search->setClearButtonEnabled(true);
    m_search->setMinimumWidth(m_search->fontMetrics().horizontalAdvance(QLatin1Char('0')) * 14);
    // Two rows, so the table side stays narrow enough for a 1280-pixel window.
    filters->addWidget(m_videoFilter);
    filters->addWidget(m_search, 1);
    leftLayout->addLayout(filters);
    auto* limits = new QHBoxLayout;
    limits->addWidget(m_minLength);
    limits->addWidget(m_handsOnly);
    limits->addStretch(1);
    leftLayout->addLayout(limits);

    m_table->setObjectName(QStringLiteral("trackTable"));
    m_table->setModel(m_proxy);
    m_table->setSortingEnabled(true);
    m_table->sortByColumn(TrackTableModel::VideoColumn, Qt::AscendingOrder);
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->setAlternatingRowColors(true);
    m_table->setWordWrap(false);
    m_table->verticalHeader()->hide();
    // Fixed row heights and column widths: nothing ever measures all 50k rows.
    m_table->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
    m_table->verticalHeader()->setDefaultSectionSize(m_table->fontMetrics().height() + 6);
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
    m_table->horizontalHeader()->setStretchLastSection(true);
    const int digit = m_table->fontMetrics().horizontalAdvance(QLatin1Char('0'));
    const int widths[] = {9, 6, 8, 8, 7, 6, 9, 9};
    for (int c = 0; c < TrackTableModel::ColumnCount; ++c)
        m_table->setColumnWidth(c, widths[c] * digit + 16);
    leftLayout->addWidget(m_table, 1);
    m_count->setStyleSheet(QStringLiteral("color: palette(dark);"));
    leftLayout->addWidget(m_count);

    // Right: the player on top, crops and plots below.
    auto* right = new QSplitter(Qt::Vertical, this);
    auto* top = new QWidget(right);
    auto* topLayout = new QVBoxLayout(top);
    topLayout->setContentsMargins(0, 6, 6, 0);
    m_trackTitle->setStyleSheet(QStringLiteral("font-weight: 600;"));
    topLayout->addWidget(m_trackTitle);
    topLayout->addWidget(m_player, 1);
    right->addWidget(top);
    right->addWidget(m_filmstrip);
    right->addWidget(m_plot);
    // Shorter than the plot's own minimum, so the inspector fits a 720-pixel-high window.
    m_plot->setMinimumHeight(150);
    right->setStretchFactor(0, 5);
    right->setStretchFactor(1, 2);
    right->setStretchFactor(2, 3);

    auto* split = new QSplitter(Qt::Horizontal, this);
    split->addWidget(left);
    split->addWidget(right);
    split->setStretchFactor(0, 2);
    split->setStretchFactor(1, 3);
    split->setSizes({520, 800});
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(split);

    connect(m_videoFilter, &QComboBox::activated, this, [this](int i) {
        m_proxy->setVideoFilter(m_videoFilter->itemData(i).toLongLong());
        refreshCount();
    });
    connect(m_minLength, &QSpinBox::valueChanged, this, [this](int v) {
        m_proxy->setMinLength(v);
        refreshCount();
    });
    connect(m_handsOnly, &QCheckBox::toggled, this, [this](bool on) {
        m_proxy->setHandsOnly(on);
        refreshCount();
    });
    connect(m_search, &QLineEdit::textChanged, this, [this](const QString& text) {
        m_proxy->setSearchText(text);
        refreshCount();
    });
    connect(m_table->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
            &TracksView::onCurrentChanged);
    connect(m_table, &QTableView::activated, this, [this](const QModelIndex& index) {
        const TrackRow& row = m_model->trackAt(m_proxy->mapToSource(index).row());
        Q_EMIT browseRequested(row.videoId, row.startFrame, row.trackId);
    });
    connect(m_player, &VideoPlayer::annotationsLoaded, this, &TracksView::refreshInspector);
    connect(m_player->controller(), &PlaybackController::positionChanged, this, [this](qint64 f) {
        m_filmstrip->setCurrentFrame(f);
        m_plot->setCurrentFrame(double(f));
    });
    connect(m_filmstrip, &TrackFilmstrip::sampleActivated, this,
            [this](int, int frame) { m_player->seek(frame); });
    connect(m_plot, &TrackPlot::frameClicked, m_player, &VideoPlayer::seek);

    connect(&m_session, &ProjectSession::projectOpened, this, &TracksView::reload);
    connect(&m_session, &ProjectSession::projectAboutToClose, this, [this] {
        ++m_loadId;
        m_player->closeVideo(tr("No project open"));
    });
    connect(&m_session, &ProjectSession::projectClosed, this, [this] { setTable({}); });
    connect(&m_session, &ProjectSession::dataChanged, this, [this](const QString& what) {
        if (what == QLatin1String("tracks") || what == QLatin1String("videos"))
            reload();
    });
    if (m_session.project())
        reload();
    else
        setTable({});
}

TracksView::~TracksView() = default;

void TracksView::reload()
{
    db::Project* project = m_session.project();
    const quint64 loadId = ++m_loadId;
    if (!project) {
        setTable({});
        return;
    }
    m_loading = true;
    updateBusy();
    m_count->setText(tr("Loading tracks…"));
    auto* watcher = new QFutureWatcher<TrackTable>(this);
    connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, loadId] {
        watcher->deleteLater();
        if (loadId != m_loadId)
            return;
        try {
            setTable(loaderResult(watcher->future()));
        } catch (const std::exception& e) {
            setTable({});
            m_count->setText(tr("Tracks not loaded: %1").arg(QString::fromUtf8(e.what())));
        }
    });
    // Sorted on the loader by the header's order now; setTable re-sorts only if it changes.
    const QHeaderView* header = m_table->horizontalHeader();
    watcher->setFuture(runLoader([file = project->file(), column = header->sortIndicatorSection(),
                                  order = header->sortIndicatorOrder()] {
        db::Connection connection = db::Connection::open(file, db::Connection::Mode::ReadOnly);
        core::Feedback feedback;
        return loadTrackTable(connection, feedback, column, order);
    }));
}

void TracksView::setTable(TrackTable table)
{
    m_loading = false;
    const qint64 keep = m_track;
    const qint64 filter = m_proxy->videoFilter();
    {
        const QSignalBlocker block(m_videoFilter);
        m_videoFilter->clear();
        m_videoFilter->addItem(tr("All videos"), qint64(0));
        for (int i = 0; i < table.videoCodes.size(); ++i)
            m_videoFilter->addItem(table.videoCodes[i], qint64(table.videoIds[std::size_t(i)]));
        const int at = m_videoFilter->findData(filter);
        m_videoFilter->setCurrentIndex(std::max(0, at));
        if (at < 0)
            m_proxy->setVideoFilter(0);
    }
    m_model->setTable(std::move(table));
    const QHeaderView* header = m_table->horizontalHeader();
    m_model->sort(header->sortIndicatorSection(), header->sortIndicatorOrder()); // no-op if sorted
    refreshCount();
    if (keep && !selectTrack(keep)) {
        m_track = 0;
        m_shownTrack = 0;
        m_filmstrip->clear();
        m_plot->clear();
        m_trackTitle->clear();
    }
    if (!m_track && isVisible())
        selectFirst();
    updateBusy();
    Q_EMIT tableLoaded();
}

void TracksView::refreshCount()
{
    if (m_loading)
        return;
    const int total = m_model->rowCount();
    if (total == 0) {
        m_count->setText(m_session.project() ? tr("No object tracks: handprobe mine --project FILE")
                                             : tr("No project open"));
        return;
    }
    m_count->setText(tr("%1 of %2 tracks")
                         .arg(QLocale().toString(m_proxy->rowCount()), QLocale().toString(total)));
}

void TracksView::updateBusy()
{
    setProperty("hpLoading", m_loading || (m_track != 0 && m_shownTrack != m_track));
}

void TracksView::showEvent(QShowEvent* event)
{
    QWidget::showEvent(event);
    if (!m_track && !m_loading)
        selectFirst();
}

void TracksView::selectFirst()
{
    if (m_proxy->rowCount() == 0)
        return;
    const QModelIndex first = m_proxy->index(0, 0);
    m_table->selectionModel()->setCurrentIndex(first, QItemSelectionModel::ClearAndSelect |
                                                          QItemSelectionModel::Rows);
}

bool TracksView::selectTrack(qint64 trackId)
{
    const int sourceRow = m_model->rowOfTrack(trackId);
    if (sourceRow < 0)
        return false;
    QModelIndex index = m_proxy->mapFromSource(m_model->index(sourceRow, 0));
    if (!index.isValid()) {
        // The widgets first (their signals may not fire when unchanged), then the proxy.
        m_search->clear();
        m_handsOnly->setChecked(false);
        m_minLength->setValue(0);
        m_proxy->setSearchText({});
        m_proxy->setHandsOnly(false);
        m_proxy->setMinLength(0);
        m_proxy->setVideoFilter(0);
        m_videoFilter->setCurrentIndex(0);
        refreshCount();
        index = m_proxy->mapFromSource(m_model->index(sourceRow, 0));
    }
    m_table->selectionModel()->setCurrentIndex(index, QItemSelectionModel::ClearAndSelect |
                                                          QItemSelectionModel::Rows);
    m_table->scrollTo(index);
    return true;
}

void TracksView::onCurrentChanged()
{
    const QModelIndex current = m_table->selectionModel()->currentIndex();
    if (!current.isValid())
        return;
    showTrack(m_proxy->mapToSource(current).row());
}

void TracksView::showTrack(int sourceRow)
{
    db::Project* project = m_session.project();
    if (!project || sourceRow < 0 || sourceRow >= m_model->rowCount())
        return;
    const TrackRow& row = m_model->trackAt(sourceRow);
    m_track = row.trackId;
    m_shownTrack = 0;
    m_trackTitle->setText(tr("%1 · track #%2 · frames %3–%4 · %5 entries")
                              .arg(m_model->table().videoCodes.value(row.videoRow))
                              .arg(row.trackIndex)
                              .arg(row.startFrame)
                              .arg(row.endFrame)
                              .arg(row.length));
    m_filmstrip->clear(tr("Loading crops…"));
    m_plot->clear();
    updateBusy();

    const std::optional<db::VideoRecord> video =
        db::VideoRepository(project->connection()).findById(row.videoId);
    if (!video)
        return;
    VideoSource source;
    source.videoId = row.videoId;
    source.code = QString::fromStdString(video->code);
    source.path = QString::fromStdString(project->resolvePath(video->path).string());
    source.indexCacheDir = QString::fromStdString((project->dataDir() / "video-index").string());
    source.proxyDir = QString::fromStdString(core::scrubProxyDir(project->dataDir()).string());
    m_trackFps = video->fps;
    m_trackVideo = row.videoId;
    const bool sameVideo = m_player->source().videoId == row.videoId;
    m_player->openVideo(source, row.startFrame,
                        sameVideo ? AnnotationLoader{}
                                  : projectAnnotationLoader(project->file(), project->dataDir(),
                                                            row.videoId, video->frameCount));

    if (sameVideo)
        refreshInspector();
}

void TracksView::refreshInspector()
{
    const auto& annotations = m_player->annotations();
    if (!m_track || m_shownTrack == m_track || !annotations ||
        m_player->source().videoId != m_trackVideo)
        return;
    const int row = annotations->rowOfTrackId(m_track);
    if (row < 0)
        return;
    m_player->highlightTrack(row);
    const TrackSpan& track = annotations->tracks[std::size_t(row)];
    const TrackAnalysis analysis = analyseTrack(track, annotations->detections, m_trackFps);
    m_plot->setSeries(trackPlotSeries(analysis));
    // The stored samples are what the strips show; without them, the recomputed ones.
    std::vector<FilmstripSample> samples;
    for (const core::ObjectTrackSample& s :
         track.samples.empty() ? analysis.mined.samples : track.samples)
        samples.push_back({s.frame, s.object, s.hand});
    const bool rendered = std::any_of(track.strips.begin(), track.strips.end(),
                                      [](const TrackStrip& s) { return !s.objectPath.isEmpty(); });
    m_filmstrip->setTrack(std::move(samples), track.strips,
                          rendered ? QString()
                                   : tr("No crops stored for this track (mined with --no-crops?)"));
    m_filmstrip->setCurrentFrame(m_player->controller()->position());
    m_shownTrack = m_track;
    updateBusy();
    Q_EMIT trackShown(m_track);
}

} // namespace hp::ui
