// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/views/neighboursview.h"

#include "db/project.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/neighbours/stripcrops.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

namespace hp::ui {
namespace {

constexpr int kThumb = 96;
constexpr int kRowRole = Qt::UserRole;

std::shared_ptr<const NeighbourSet> loadSet(const QString& path)
{
    return std::make_shared<const NeighbourSet>(loadEmbeddingSet(path));
}

/// "track/sample" typed by the user; an empty track when it does not parse.
CropKey parseCrop(const QString& text)
{
    const qsizetype slash = text.lastIndexOf(QLatin1Char('/'));
    bool ok = false;
    const int sample = slash > 0 ? text.mid(slash + 1).trimmed().toInt(&ok) : 0;
    return ok ? CropKey{text.left(slash).trimmed(), sample} : CropKey{};
}

} // namespace

NeighboursView::NeighboursView(ProjectSession& session, QWidget* parent)
    : QWidget(parent)
    , m_session(session)
    , m_file(new QComboBox(this))
    , m_queryFile(new QComboBox(this))
    , m_crop(new QLineEdit(this))
    , m_k(new QSpinBox(this))
    , m_onePerVideo(new QCheckBox(tr("One per video"), this))
    , m_queryImage(new QLabel(this))
    , m_grid(new QListWidget(this))
    , m_status(new QLabel(this))
    , m_embed(new QPushButton(tr("Embed with checkpoint…"), this))
{
    auto* open = new QPushButton(tr("Open…"), this);
    auto* find = new QPushButton(tr("Find neighbours"), this);
    m_file->setMinimumContentsLength(14);
    m_file->setToolTip(tr("Embeddings searched (object crops), from `handprobe embed`"));
    m_queryFile->setMinimumContentsLength(12);
    m_queryFile->setToolTip(tr("TSC+OHC hand -> object: embeddings of the hand crops "
                               "(`embed --network hand`) to query with"));
    m_crop->setPlaceholderText(tr("track/sample, e.g. P01_01_01_0_0/3"));
    m_k->setRange(1, 200);
    m_k->setValue(12);
    m_k->setPrefix(tr("k = "));
    m_onePerVideo->setToolTip(tr("The best crop of each video only, none from the query's "
                                 "video (§8)"));
    m_queryImage->setFixedSize(kThumb * 2, kThumb * 2);
    m_queryImage->setAlignment(Qt::AlignCenter);
    m_queryImage->setFrameShape(QFrame::StyledPanel);
    m_grid->setViewMode(QListView::IconMode);
    m_grid->setIconSize(QSize(kThumb, kThumb));
    m_grid->setGridSize(QSize(kThumb + 40, kThumb + 56));
    m_grid->setResizeMode(QListView::Adjust);
    m_grid->setMovement(QListView::Static);
    m_grid->setWordWrap(true);
    m_grid->setUniformItemSizes(true);
    m_status->setWordWrap(true);
    m_embed->setToolTip(tr("Embed the project's crops with a `train states` checkpoint (the "
                           "same as `handprobe embed`), then search the new file"));

    auto* bar = new QHBoxLayout;
    bar->addWidget(new QLabel(tr("Embeddings:"), this));
    bar->addWidget(m_file, 1);
    bar->addWidget(open);
    bar->addWidget(m_embed);
    bar->addWidget(new QLabel(tr("Query with:"), this));
    bar->addWidget(m_queryFile, 1);
    bar->addWidget(m_k);
    bar->addWidget(m_onePerVideo);
    auto* queryBar = new QHBoxLayout;
    queryBar->addWidget(new QLabel(tr("Crop:"), this));
    queryBar->addWidget(m_crop, 1);
    queryBar->addWidget(find);
    auto* side = new QVBoxLayout;
    side->addWidget(new QLabel(tr("Query crop"), this));
    side->addWidget(m_queryImage);
    side->addWidget(m_status);
    side->addStretch(1);
    auto* body = new QHBoxLayout;
    body->addLayout(side);
    body->addWidget(m_grid, 1);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(bar);
    layout->addLayout(queryBar);
    layout->addLayout(body, 1);
    m_status->setText(tr("No embeddings: run `handprobe embed --project … --out "
                         "<project>.data/embeddings/X.npy`, or open a .npy."));

    connect(open, &QPushButton::clicked, this, [this] {
        const QString file = QFileDialog::getOpenFileName(this, tr("Open embeddings"), QString(),
                                                          tr("NumPy arrays (*.npy)"));
        QString error;
        if (!file.isEmpty() && !openEmbeddings(file, &error))
            m_status->setText(error);
    });
    connect(m_file, &QComboBox::activated, this, [this](int index) {
        QString error;
        if (!openEmbeddings(m_file->itemData(index).toString(), &error))
            m_status->setText(error);
    });
    connect(m_queryFile, &QComboBox::activated, this, [this](int index) {
        QString error;
        if (!openQueryEmbeddings(m_queryFile->itemData(index).toString(), &error))
            m_status->setText(error);
    });
    connect(m_embed, &QPushButton::clicked, this, [this] {
        if (m_embedJob)
            m_session.jobs()->cancel(m_embedJob);
        else
            chooseEmbedding();
    });
    connect(m_session.jobs(), &JobRunner::jobFinished, this,
            [this](int id, const JobOutcome& outcome) {
                if (id && id == m_embedJob)
                    onEmbedFinished(outcome);
            });
    const auto findTyped = [this] { showNeighbours(parseCrop(m_crop->text())); };
    connect(find, &QPushButton::clicked, this, findTyped);
    connect(m_crop, &QLineEdit::returnPressed, this, findTyped);
    connect(m_k, &QSpinBox::valueChanged, this, &NeighboursView::rerun);
    connect(m_onePerVideo, &QCheckBox::toggled, this, &NeighboursView::rerun);
    connect(m_grid, &QListWidget::itemActivated, this,
            [this](QListWidgetItem* item) { activate(m_grid->row(item)); });
    connect(&m_session, &ProjectSession::projectOpened, this, &NeighboursView::onProjectOpened);
    connect(&m_session, &ProjectSession::projectClosed, this, [this] {
        m_crops.reset();
        m_grid->clear();
        m_hits.clear();
    });
}

NeighboursView::~NeighboursView() = default;

void NeighboursView::onProjectOpened()
{
    m_crops = std::make_unique<StripCrops>(*m_session.project());
    refreshFileChoices();
    if (m_file->count() > 0) {
        QString error;
        if (!openEmbeddings(m_file->itemData(0).toString(), &error))
            m_status->setText(error);
    }
}

void NeighboursView::refreshFileChoices()
{
    // The project's embeddings folder first (newest first), then embed outputs (a .npy with
    // an .index.csv) in the project's folder and one level below it (the demo's states/).
    QStringList files;
    const db::Project* project = m_session.project();
    if (!project)
        return;
    const QDir data(QString::fromStdString((project->dataDir() / "embeddings").string()));
    for (const QFileInfo& f :
         data.entryInfoList({QStringLiteral("*.npy")}, QDir::Files, QDir::Time))
        files << f.absoluteFilePath();
    const QDir top = QFileInfo(QString::fromStdString(project->file().string())).absoluteDir();
    QList<QDir> dirs{top};
    for (const QFileInfo& d : top.entryInfoList(QDir::Dirs | QDir::NoDotAndDotDot))
        dirs << QDir(d.absoluteFilePath());
    for (const QDir& dir : dirs)
        for (const QFileInfo& f : dir.entryInfoList({QStringLiteral("*.npy")}, QDir::Files))
            if (QFileInfo::exists(
                    dir.filePath(f.completeBaseName() + QStringLiteral(".index.csv"))) &&
                !files.contains(f.absoluteFilePath()))
                files << f.absoluteFilePath();
    const QSignalBlocker blockFile(m_file), blockQuery(m_queryFile);
    m_file->clear();
    m_queryFile->clear();
    m_queryFile->addItem(tr("the same crops (object → object)"), QString());
    for (const QString& f : files) {
        const QString shown = top.relativeFilePath(f);
        m_file->addItem(shown, f);
        m_queryFile->addItem(tr("hand crops: %1").arg(shown), f);
    }
}

bool NeighboursView::openEmbeddings(const QString& npyPath, QString* error)
{
    try {
        setEmbeddings(loadSet(npyPath), m_query);
        const int index = m_file->findData(npyPath);
        if (index >= 0)
            m_file->setCurrentIndex(index);
        return true;
    } catch (const std::exception& e) {
        if (error)
            *error = QString::fromUtf8(e.what());
        return false;
    }
}

bool NeighboursView::openQueryEmbeddings(const QString& npyPath, QString* error)
{
    try {
        setEmbeddings(m_database, npyPath.isEmpty() ? nullptr : loadSet(npyPath));
        return true;
    } catch (const std::exception& e) {
        if (error)
            *error = QString::fromUtf8(e.what());
        return false;
    }
}

void NeighboursView::setEmbeddings(std::shared_ptr<const NeighbourSet> database,
                                   std::shared_ptr<const NeighbourSet> query)
{
    m_database = std::move(database);
    m_query = std::move(query);
    if (m_database && m_query && m_query->dim() != m_database->dim()) {
        m_status->setText(tr("The query embeddings are %1-d, the searched ones %2-d: not the "
                             "same network's space")
                              .arg(m_query->dim())
                              .arg(m_database->dim()));
        m_query.reset();
    }
    const NeighbourSet* q = m_query ? m_query.get() : m_database.get();
    if (q && m_queryRow >= q->rows())
        m_queryRow = -1;
    if (m_queryRow < 0 && q && q->rows() > 0)
        m_queryRow = 0; // something to look at straight away
    rerun();
}

void NeighboursView::setK(int k)
{
    m_k->setValue(k);
}

void NeighboursView::setOnePerVideo(bool enabled)
{
    m_onePerVideo->setChecked(enabled);
}

bool NeighboursView::showNeighbours(const CropKey& crop)
{
    const NeighbourSet* q = m_query ? m_query.get() : m_database.get();
    const qint64 row = q && !crop.track.isEmpty() ? q->rowOf(crop) : -1;
    if (row < 0) {
        m_status->setText(
            crop.track.isEmpty()
                ? tr("Type a crop as track/sample (e.g. P01_01_01_0_0/3).")
                : tr("%1/%2 is not in the query embeddings.").arg(crop.track).arg(crop.sample));
        return false;
    }
    return showNeighboursOfRow(row);
}

bool NeighboursView::showNeighboursOfId(const QString& id)
{
    const NeighbourSet* q = m_query ? m_query.get() : m_database.get();
    if (!q || q->rowOfId(id) < 0) {
        m_status->setText(tr("%1 is not in the query embeddings (embed the crops with "
                             "`handprobe embed --images <project>.data/crops`).")
                              .arg(id));
        return false;
    }
    return showNeighboursOfRow(q->rowOfId(id));
}

bool NeighboursView::showNeighboursOfRow(qint64 row)
{
    const NeighbourSet* q = m_query ? m_query.get() : m_database.get();
    if (!q || row < 0 || row >= q->rows())
        return false;
    m_queryRow = row;
    rerun();
    return true;
}

void NeighboursView::rerun()
{
    m_grid->clear();
    m_hits.clear();
    const NeighbourSet* q = m_query ? m_query.get() : m_database.get();
    if (!m_database || !q || m_queryRow < 0)
        return;
    const CropKey crop = q->crop(m_queryRow);
    const QString video = q->video(m_queryRow);
    // In hand -> object the query is not a row of the searched set; its own crop still is.
    const qint64 self = m_query ? m_database->rowOf(crop) : m_queryRow;
    QElapsedTimer timer;
    timer.start();
    try {
        m_hits = m_database->search(q->vector(m_queryRow), m_k->value(), m_onePerVideo->isChecked(),
                                    video, self);
    } catch (const std::exception& e) {
        m_status->setText(QString::fromUtf8(e.what()));
        return;
    }
    const double ms = timer.nsecsElapsed() / 1e6;
    if (!crop.track.isEmpty())
        m_crop->setText(QStringLiteral("%1/%2").arg(crop.track).arg(crop.sample));
    const QImage queryImage = thumbnail(*q, m_queryRow, bool(m_query));
    m_queryImage->setPixmap(queryImage.isNull() ? QPixmap()
                                                : QPixmap::fromImage(queryImage.scaled(
                                                      m_queryImage->size(), Qt::KeepAspectRatio,
                                                      Qt::SmoothTransformation)));
    if (queryImage.isNull())
        m_queryImage->setText(tr("(no image)"));

    for (const core::NeighbourHit& hit : m_hits) {
        const CropKey c = m_database->crop(hit.row);
        auto* item = new QListWidgetItem(m_grid);
        item->setText(QStringLiteral("%1\n%2")
                          .arg(hit.score, 0, 'f', 3)
                          .arg(c.track.isEmpty()
                                   ? QStringLiteral("#%1").arg(hit.row)
                                   : QStringLiteral("%1/%2").arg(c.track).arg(c.sample)));
        item->setData(kRowRole, qint64(hit.row));
        const QImage image = thumbnail(*m_database, hit.row, false);
        if (!image.isNull())
            item->setIcon(QPixmap::fromImage(
                image.scaled(kThumb, kThumb, Qt::KeepAspectRatio, Qt::SmoothTransformation)));
        QStringList tip{tr("cosine %1").arg(hit.score, 0, 'f', 4)};
        const EmbeddingSet& set = m_database->embeddings();
        for (qsizetype col = 0; col < set.columns.size(); ++col)
            tip << set.columns[col] + QStringLiteral(": ") + set.labels[col][hit.row];
        tip << tr("double-click: show the frame");
        item->setToolTip(tip.join(QLatin1Char('\n')));
    }
    m_status->setText(tr("%1 neighbours of %2 (%3) among %4 crops, %5 → object%6, in %7 ms")
                          .arg(m_hits.size())
                          .arg(m_crop->text(), video.isEmpty() ? tr("no video") : video)
                          .arg(m_database->rows())
                          .arg(m_query ? tr("hand") : tr("object"))
                          .arg(m_onePerVideo->isChecked() ? tr(", one per video") : QString())
                          .arg(ms, 0, 'f', 1));
}

void NeighboursView::chooseEmbedding()
{
    const QString checkpoint = QFileDialog::getOpenFileName(
        this, tr("Embed with checkpoint"), QString(), tr("Checkpoints (*.pt *.pth);;All (*)"));
    if (checkpoint.isEmpty())
        return;
    const QStringList kinds{tr("Head features, object network (§8 neighbours)"),
                            tr("Head features, hand network (TSC+OHC hand → object query)"),
                            tr("Trunk features, object network (512-d, the linear probe's)")};
    bool ok = false;
    const QString kind = QInputDialog::getItem(this, tr("Embed with checkpoint"), tr("Features:"),
                                               kinds, 0, false, &ok);
    if (!ok)
        return;
    EmbedJobRequest request;
    request.checkpoint = checkpoint;
    const qsizetype choice = kinds.indexOf(kind);
    request.options.layer = choice == 2 ? ml::EmbeddingLayer::Trunk : ml::EmbeddingLayer::Head;
    request.options.network =
        choice == 1 ? ml::EmbeddingNetwork::Hand : ml::EmbeddingNetwork::Object;
    embedWithCheckpoint(std::move(request));
}

int NeighboursView::embedWithCheckpoint(EmbedJobRequest request)
{
    db::Project* project = m_session.project();
    if (!project || m_embedJob) {
        m_status->setText(project ? tr("An embedding is already running.")
                                  : tr("Open a project to embed its crops."));
        return 0;
    }
    try {
        m_embedJob = submitEmbedJob(*m_session.jobs(), *project, request);
    } catch (const std::exception& e) {
        m_status->setText(QString::fromUtf8(e.what()));
        return 0;
    }
    m_embed->setText(tr("Cancel embedding"));
    m_status->setText(tr("Embedding the crops with %1… (progress in the Jobs dock)")
                          .arg(QFileInfo(request.checkpoint).fileName()));
    m_embedRequest = std::move(request);
    return m_embedJob;
}

void NeighboursView::onEmbedFinished(const JobOutcome& outcome)
{
    m_embedJob = 0;
    const EmbedJobRequest& request = m_embedRequest;
    m_embed->setText(tr("Embed with checkpoint…"));
    if (outcome.status != JobOutcome::Status::Succeeded) {
        m_status->setText(tr("Embedding stopped: %1").arg(outcome.message));
        return;
    }
    refreshFileChoices();
    QString error;
    const bool hand = request.options.network == ml::EmbeddingNetwork::Hand;
    if (!(hand ? openQueryEmbeddings(request.out, &error) : openEmbeddings(request.out, &error))) {
        m_status->setText(error);
        return;
    }
    if (hand)
        m_queryFile->setCurrentIndex(std::max(0, m_queryFile->findData(request.out)));
}

QImage NeighboursView::thumbnail(const NeighbourSet& set, qint64 row, bool hand)
{
    const EmbeddingSet& e = set.embeddings();
    if (row < e.images.size() && !e.images[row].isEmpty())
        return QImage(e.images[row]);
    const CropKey c = set.crop(row);
    if (m_crops && !c.track.isEmpty())
        return m_crops->crop(c, hand);
    // `embed --images <project>.data/crops`: the row's id is the states crop's file name.
    const qsizetype idColumn = e.columns.indexOf(QStringLiteral("id"));
    if (idColumn < 0 || !m_session.project())
        return {};
    return QImage(QString::fromStdString((m_session.project()->dataDir() / "crops").string()) +
                  QLatin1Char('/') + e.labels[idColumn][row]);
}

void NeighboursView::activate(int index)
{
    if (!m_database || !m_crops || index < 0 || index >= int(m_hits.size()))
        return;
    const qint64 row = m_hits[std::size_t(index)].row;
    const std::optional<CropLocation> where =
        m_crops->locate(m_database->crop(row), m_database->video(row));
    if (!where) {
        m_status->setText(tr("Crop #%1 is not a stored track sample of this project.").arg(row));
        return;
    }
    Q_EMIT browseRequested(where->videoId, where->frame, where->trackId);
}

} // namespace hp::ui
