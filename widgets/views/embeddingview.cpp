// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/views/embeddingview.h"

#include "core/base/feedback.h"
#include "core/embedding/pca.h"
#include "core/embedding/tsne.h"
#include "db/project.h"
#include "widgets/common/projectsession.h"
#include "widgets/jobs/jobrunner.h"
#include "widgets/plots/embeddingplot.h"

#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QToolTip>
#include <QVBoxLayout>

#include <memory>

namespace hp::ui {
namespace {

constexpr int kGridLimit = 400; ///< crops shown for a selection
constexpr int kThumb = 72;

} // namespace

EmbeddingView::EmbeddingView(ProjectSession& session, QWidget* parent)
    : QWidget(parent)
    , m_session(session)
    , m_plot(new EmbeddingPlot(this))
    , m_grid(new QListWidget(this))
    , m_method(new QComboBox(this))
    , m_colour(new QComboBox(this))
    , m_perplexity(new QSpinBox(this))
    , m_compute(new QPushButton(tr("Compute"), this))
    , m_status(new QLabel(this))
{
    auto* open = new QPushButton(tr("Open embeddings…"), this);
    m_method->addItems({tr("PCA"), tr("t-SNE")});
    m_perplexity->setRange(2, 200);
    m_perplexity->setValue(30);
    m_perplexity->setPrefix(tr("perplexity "));
    m_perplexity->setToolTip(tr("t-SNE: effective number of neighbours per point"));
    m_colour->setMinimumContentsLength(12);
    m_grid->setViewMode(QListView::IconMode);
    m_grid->setIconSize(QSize(kThumb, kThumb));
    m_grid->setResizeMode(QListView::Adjust);
    m_grid->setUniformItemSizes(true);
    m_grid->setMinimumWidth(220);
    m_status->setText(tr("No embeddings: open a .npy from `handprobe embed`."));

    auto* bar = new QHBoxLayout;
    bar->addWidget(open);
    bar->addWidget(new QLabel(tr("Map:"), this));
    bar->addWidget(m_method);
    bar->addWidget(m_perplexity);
    bar->addWidget(m_compute);
    bar->addSpacing(12);
    bar->addWidget(new QLabel(tr("Colour by:"), this));
    bar->addWidget(m_colour);
    bar->addWidget(m_status, 1);
    auto* split = new QSplitter(Qt::Horizontal, this);
    split->addWidget(m_plot);
    split->addWidget(m_grid);
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 1);
    split->setSizes({1000, 320}); // the map gets most of the width
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(bar);
    layout->addWidget(split, 1);

    connect(open, &QPushButton::clicked, this, [this] {
        const QString file = QFileDialog::getOpenFileName(this, tr("Open embeddings"), QString(),
                                                          tr("NumPy arrays (*.npy)"));
        QString error;
        if (!file.isEmpty() && !openEmbeddings(file, &error))
            m_status->setText(error);
    });
    connect(m_compute, &QPushButton::clicked, this, &EmbeddingView::computeLayout);
    connect(m_colour, &QComboBox::currentIndexChanged, this, &EmbeddingView::recolour);
    connect(m_plot, &EmbeddingPlot::selectionChanged, this, &EmbeddingView::showSelection);
    connect(m_plot, &EmbeddingPlot::hovered, this, [this](int index, QPoint globalPos) {
        if (index < 0 || index >= m_set.images.size() || m_set.images[index].isEmpty()) {
            QToolTip::hideText();
            return;
        }
        QString text = QStringLiteral("<img src=\"%1\" width=%2><br>#%3")
                           .arg(m_set.images[index].toHtmlEscaped())
                           .arg(kThumb * 2)
                           .arg(index);
        for (qsizetype c = 0; c < m_set.columns.size(); ++c)
            text +=
                QStringLiteral("<br>%1: %2")
                    .arg(m_set.columns[c].toHtmlEscaped(), m_set.labels[c][index].toHtmlEscaped());
        QToolTip::showText(globalPos, text, m_plot);
    });
    connect(&m_session, &ProjectSession::projectOpened, this,
            &EmbeddingView::loadProjectEmbeddings);
}

void EmbeddingView::loadProjectEmbeddings()
{
    db::Project* project = m_session.project();
    if (!project)
        return;
    const QDir dir(QString::fromStdString((project->dataDir() / "embeddings").string()));
    const QFileInfoList files =
        dir.entryInfoList({QStringLiteral("*.npy")}, QDir::Files, QDir::Time);
    if (!files.isEmpty()) {
        QString error;
        if (!openEmbeddings(files.first().absoluteFilePath(), &error))
            m_status->setText(error);
    }
}

bool EmbeddingView::openEmbeddings(const QString& npyPath, QString* error)
{
    try {
        setEmbeddings(loadEmbeddingSet(npyPath));
        return true;
    } catch (const std::exception& e) {
        if (error)
            *error = QString::fromUtf8(e.what());
        return false;
    }
}

void EmbeddingView::setEmbeddings(EmbeddingSet set)
{
    m_set = std::move(set);
    m_layout.clear();
    {
        const QSignalBlocker block(m_colour);
        m_colour->clear();
        m_colour->addItem(tr("(none)"));
        m_colour->addItems(m_set.columns);
        m_colour->setCurrentIndex(m_set.defaultColourColumn() + 1);
    }
    m_grid->clear();
    m_method->setCurrentIndex(0);
    computeLayout();
}

void EmbeddingView::computeLayout()
{
    if (m_set.rows < 2 || m_job)
        return;
    const bool tsne = m_method->currentIndex() == 1;
    auto result = std::make_shared<std::vector<float>>();
    auto input = std::make_shared<const EmbeddingSet>(m_set);
    const int perplexity = m_perplexity->value();
    m_compute->setEnabled(false);
    m_status->setText(tsne ? tr("t-SNE of %1 points…").arg(m_set.rows) : tr("PCA…"));
    auto elapsed = std::make_shared<QElapsedTimer>();
    elapsed->start();
    JobRunner* runner = m_session.jobs();
    m_job = runner->submit(tsne ? tr("t-SNE map (%1 points)").arg(m_set.rows)
                                : tr("PCA map (%1 points)").arg(m_set.rows),
                           [input, result, tsne, perplexity](core::Feedback& feedback) {
                               if (tsne) {
                                   core::TsneSettings settings;
                                   settings.perplexity = perplexity;
                                   *result = core::computeTsne(input->features, input->rows,
                                                               input->dim, settings, feedback)
                                                 .xy;
                               } else {
                                   const auto pca =
                                       core::computePca(input->features, input->rows, input->dim,
                                                        std::min(2, input->dim), feedback);
                                   result->assign(std::size_t(input->rows) * 2, 0.0f);
                                   for (qint64 r = 0; r < input->rows; ++r)
                                       for (int c = 0; c < pca.components; ++c)
                                           (*result)[std::size_t(r) * 2 + c] =
                                               pca.projected[std::size_t(r) * pca.components + c];
                               }
                           });
    auto connection = std::make_shared<QMetaObject::Connection>();
    *connection =
        connect(runner, &JobRunner::jobFinished, this,
                [this, result, elapsed, connection, tsne](int id, const JobOutcome& outcome) {
                    if (id != m_job)
                        return;
                    disconnect(*connection);
                    m_job = 0;
                    m_compute->setEnabled(true);
                    if (outcome.status != JobOutcome::Status::Succeeded) {
                        m_status->setText(outcome.message);
                        return;
                    }
                    m_layout = QVector<float>(result->begin(), result->end());
                    recolour();
                    m_status->setText(tr("%1 of %2 points, %3-d, in %4 s")
                                          .arg(tsne ? tr("t-SNE") : tr("PCA"))
                                          .arg(m_set.rows)
                                          .arg(m_set.dim)
                                          .arg(elapsed->elapsed() / 1000.0, 0, 'f', 1));
                    Q_EMIT layoutReady();
                });
}

void EmbeddingView::recolour()
{
    if (m_layout.isEmpty())
        return;
    QStringList names;
    const QVector<int> categories = m_set.categories(m_colour->currentIndex() - 1, &names);
    m_plot->setPoints(m_layout, categories, names);
}

void EmbeddingView::showSelection(const QVector<int>& indices)
{
    m_grid->clear();
    for (int i : indices.mid(0, kGridLimit)) {
        auto* item = new QListWidgetItem(QStringLiteral("#%1").arg(i), m_grid);
        if (i < m_set.images.size() && !m_set.images[i].isEmpty()) {
            const QPixmap thumb(m_set.images[i]);
            if (!thumb.isNull())
                item->setIcon(
                    thumb.scaled(kThumb, kThumb, Qt::KeepAspectRatio, Qt::SmoothTransformation));
        }
        QStringList tip;
        for (qsizetype c = 0; c < m_set.columns.size(); ++c)
            tip << m_set.columns[c] + QStringLiteral(": ") + m_set.labels[c][i];
        item->setToolTip(tip.join(QLatin1Char('\n')));
    }
    m_status->setText(tr("%1 selected").arg(indices.size()));
}

} // namespace hp::ui
