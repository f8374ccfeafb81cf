// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/views/trainingview.h"

#include "db/jobrepository.h"
#include "db/project.h"
#include "widgets/common/projectsession.h"
#include "widgets/launcher/headlessjob.h"
#include "widgets/launcher/jobschema.h"
#include "widgets/launcher/launcherdialog.h"
#include "widgets/plots/lossplot.h"
#include "widgets/training/jobhistorymodel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSlider>
#include <QSplitter>
#include <QTableView>
#include <QTimer>
#include <QVBoxLayout>

#include <set>

namespace hp::ui {
namespace {

constexpr int kRefreshMs = 1000;

QColor runColour(qint64 jobId)
{
    static const QColor palette[] = {
        QColor(31, 119, 180),  QColor(255, 127, 14), QColor(44, 160, 44),   QColor(214, 39, 40),
        QColor(148, 103, 189), QColor(140, 86, 75),  QColor(227, 119, 194), QColor(127, 127, 127),
        QColor(188, 189, 34),  QColor(23, 190, 207)};
    return palette[std::size_t(jobId % 10)];
}

/// Why the curves are empty, and what would draw some.
QString emptyPlotText(int jobs, qsizetype selected, const QString& series)
{
    if (jobs == 0)
        return TrainingView::tr("No training job yet: “New job…” starts one");
    if (selected == 0)
        return TrainingView::tr("Select jobs in the table to draw their curves");
    if (series.isEmpty())
        return TrainingView::tr("The selected jobs have reported no metrics yet");
    return TrainingView::tr("No “%1” values for the selected jobs yet").arg(series);
}

} // namespace

TrainingView::TrainingView(ProjectSession& session, QWidget* parent)
    : QWidget(parent)
    , m_session(session)
    , m_model(new JobHistoryModel(this))
    , m_table(new QTableView(this))
    , m_plot(new LossPlot(this))
    , m_series(new QComboBox(this))
    , m_smoothing(new QSlider(Qt::Horizontal, this))
    , m_log(new QPlainTextEdit(this))
    , m_progress(new QProgressBar(this))
    , m_detail(new QLabel(this))
    , m_clone(new QPushButton(tr("Clone…"), this))
    , m_resume(new QPushButton(tr("Resume"), this))
    , m_cancel(new QPushButton(tr("Cancel"), this))
    , m_timer(new QTimer(this))
{
    auto* newButton = new QPushButton(tr("New job…"), this);
    auto* png = new QPushButton(tr("PNG…"), this);
    auto* csv = new QPushButton(tr("CSV…"), this);
    auto* logScale = new QCheckBox(tr("log y"), this);
    m_smoothing->setRange(0, 99);
    m_smoothing->setValue(60);
    m_smoothing->setMaximumWidth(140);
    m_smoothing->setToolTip(tr("Smoothing of the solid curves (exponential moving average)"));
    m_series->setMinimumContentsLength(14);
    m_series->setToolTip(tr("Metric series drawn for the selected jobs"));

    m_table->setModel(m_model);
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::ExtendedSelection);
    m_table->verticalHeader()->hide();
    m_table->horizontalHeader()->setStretchLastSection(true);
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
    m_table->setColumnWidth(JobHistoryModel::IdColumn, 40);
    m_table->setColumnWidth(JobHistoryModel::KindColumn, 100);
    m_table->setColumnWidth(JobHistoryModel::TitleColumn, 200);
    m_table->setColumnWidth(JobHistoryModel::StatusColumn, 80);
    m_table->setColumnWidth(JobHistoryModel::ProgressColumn, 70);
    m_table->setColumnWidth(JobHistoryModel::StageColumn, 110);
    m_table->setColumnWidth(JobHistoryModel::RateColumn, 170);
    m_table->setColumnWidth(JobHistoryModel::CreatedColumn, 140);
    m_table->setWordWrap(false);
    m_log->setReadOnly(true);
    m_log->setMaximumBlockCount(5000);
    m_log->setPlaceholderText(tr("Log of the current job"));
    m_plot->setPlaceholderText(tr("No project open"));
    m_progress->setRange(0, 1000);
    m_progress->setTextVisible(true);
    // Hidden without a current job (an empty bar reads as a text box); keeps its place so the
    // log does not jump when a job is selected.
    QSizePolicy progressPolicy = m_progress->sizePolicy();
    progressPolicy.setRetainSizeWhenHidden(true);
    m_progress->setSizePolicy(progressPolicy);
    m_progress->hide();
    m_detail->setWordWrap(true);
    m_detail->setTextInteractionFlags(Qt::TextSelectableByMouse);

    auto* buttons = new QHBoxLayout;
    buttons->addWidget(newButton);
    buttons->addWidget(m_clone);
    buttons->addWidget(m_resume);
    buttons->addWidget(m_cancel);
    buttons->addStretch(1);
    buttons->addWidget(new QLabel(tr("Series:"), this));
    buttons->addWidget(m_series);
    buttons->addWidget(new QLabel(tr("Smoothing:"), this));
    buttons->addWidget(m_smoothing);
    buttons->addWidget(logScale);
    buttons->addWidget(png);
    buttons->addWidget(csv);

    auto* details = new QWidget(this);
    auto* detailLayout = new QVBoxLayout(details);
    detailLayout->setContentsMargins(0, 0, 0, 0);
    detailLayout->addWidget(m_progress);
    detailLayout->addWidget(m_detail);
    detailLayout->addWidget(m_log, 1);

    auto* lower = new QSplitter(Qt::Horizontal, this);
    lower->addWidget(m_plot);
    lower->addWidget(details);
    lower->setStretchFactor(0, 3);
    lower->setStretchFactor(1, 2);
    lower->setSizes({900, 500}); // the curves get most of the width
    auto* split = new QSplitter(Qt::Vertical, this);
    split->addWidget(m_table);
    split->addWidget(lower);
    split->setStretchFactor(0, 2);
    split->setStretchFactor(1, 3);
    split->setSizes({280, 560});

    auto* layout = new QVBoxLayout(this);
    layout->addLayout(buttons);
    layout->addWidget(split, 1);

    m_timer->setInterval(kRefreshMs);
    connect(m_timer, &QTimer::timeout, this, &TrainingView::refresh);
    connect(newButton, &QPushButton::clicked, this, &TrainingView::newJob);
    connect(m_clone, &QPushButton::clicked, this, [this] { cloneJob(false); });
    connect(m_resume, &QPushButton::clicked, this, [this] { cloneJob(true); });
    connect(m_cancel, &QPushButton::clicked, this, &TrainingView::cancelJob);
    connect(png, &QPushButton::clicked, this, [this] { exportPlot(false); });
    connect(csv, &QPushButton::clicked, this, [this] { exportPlot(true); });
    connect(logScale, &QCheckBox::toggled, m_plot, &LossPlot::setLogarithmic);
    connect(m_smoothing, &QSlider::valueChanged, this,
            [this](int v) { m_plot->setSmoothing(v / 100.0); });
    connect(m_series, &QComboBox::currentTextChanged, this, &TrainingView::refreshPlot);
    connect(m_table->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] {
        refreshPlot();
        refreshDetails();
        updateButtons();
    });
    connect(&m_session, &ProjectSession::projectOpened, this, &TrainingView::refresh);
    connect(&m_session, &ProjectSession::projectClosed, this, [this] {
        m_model->setJobs({});
        m_plot->setPlaceholderText(tr("No project open"));
        m_plot->setRuns({});
        m_progress->hide();
        m_detail->clear();
        m_log->clear();
        m_logJob = 0;
    });
    connect(&m_session, &ProjectSession::dataChanged, this, [this](const QString& what) {
        if (what == QLatin1String("jobs"))
            refresh();
    });
    updateButtons();
}

void TrainingView::showEvent(QShowEvent* event)
{
    QWidget::showEvent(event);
    refresh();
    m_timer->start();
}

void TrainingView::hideEvent(QHideEvent* event)
{
    m_timer->stop();
    QWidget::hideEvent(event);
}

QList<qint64> TrainingView::selectedJobs() const
{
    QList<qint64> ids;
    for (const QModelIndex& index : m_table->selectionModel()->selectedRows())
        ids << index.data(JobHistoryModel::JobIdRole).toLongLong();
    return ids;
}

void TrainingView::refresh()
{
    db::Project* project = m_session.project();
    if (!project)
        return;
    try {
        db::JobRepository jobs(project->connection());
        m_model->setJobs(jobs.list());
    } catch (const std::exception& e) {
        m_detail->setText(tr("Cannot read the jobs: %1").arg(QString::fromUtf8(e.what())));
        return;
    }
    if (m_table->selectionModel()->selectedRows().isEmpty() && m_model->rowCount() > 0)
        m_table->selectRow(0); // refreshes plot and details through selectionChanged
    else {
        refreshPlot();
        refreshDetails();
    }
    updateButtons();
}

void TrainingView::refreshPlot()
{
    db::Project* project = m_session.project();
    if (!project)
        return;
    const QList<qint64> ids = selectedJobs();
    db::JobRepository jobs(project->connection());
    // The series menu: the union of the selected jobs' series, "loss" first when present.
    std::set<QString> names;
    for (qint64 id : ids)
        for (const std::string& s : jobs.metricSeries(id))
            names.insert(QString::fromStdString(s));
    QStringList list(names.begin(), names.end());
    if (list.removeOne(QStringLiteral("loss")))
        list.prepend(QStringLiteral("loss"));
    QString current = m_series->currentText();
    QStringList shown;
    for (int i = 0; i < m_series->count(); ++i)
        shown << m_series->itemText(i);
    if (shown != list) {
        const QSignalBlocker block(m_series);
        m_series->clear();
        m_series->addItems(list);
        m_series->setCurrentIndex(std::max(0, int(list.indexOf(current))));
        current = m_series->currentText();
    }
    QVector<MetricRun> runs;
    for (qint64 id : ids) {
        const int row = m_model->rowOf(id);
        const db::JobRecord* job = m_model->job(row);
        MetricRun run;
        run.name = QStringLiteral("#%1 %2").arg(id).arg(job ? QString::fromStdString(job->title)
                                                            : QString());
        run.colour = runColour(id);
        for (const db::MetricPoint& p : jobs.metrics(id, current.toStdString())) {
            run.steps << double(p.step);
            run.values << p.value;
        }
        if (!run.values.isEmpty())
            runs << run;
    }
    m_plot->setLabels(tr("step"), current);
    m_plot->setPlaceholderText(emptyPlotText(m_model->rowCount(), ids.size(), current));
    m_plot->setRuns(runs);
}

void TrainingView::refreshDetails()
{
    db::Project* project = m_session.project();
    const QModelIndex current = m_table->selectionModel()->currentIndex();
    const db::JobRecord* job = m_model->job(current.isValid() ? current.row() : -1);
    m_progress->setVisible(project && job);
    if (!project || !job) {
        m_detail->clear();
        return;
    }
    m_progress->setValue(int(job->progress * 1000));
    m_progress->setFormat(job->stage.empty()
                              ? QStringLiteral("%p%")
                              : QStringLiteral("%1 — %p%").arg(QString::fromStdString(job->stage)));
    QString detail = tr("#%1 %2: %3")
                         .arg(job->id)
                         .arg(QString::fromStdString(job->title), m_model->status(*job));
    if (!job->error.empty())
        detail += QStringLiteral("\n") + QString::fromStdString(job->error);
    m_detail->setText(detail);
    db::JobRepository jobs(project->connection());
    if (m_logJob != job->id) {
        m_log->clear();
        m_logJob = job->id;
        m_logLines = 0;
    }
    const auto lines = jobs.log(job->id);
    for (std::size_t i = m_logLines; i < lines.size(); ++i)
        m_log->appendPlainText(QStringLiteral("[%1] %2").arg(
            QString::fromStdString(lines[i].first), QString::fromStdString(lines[i].second)));
    m_logLines = lines.size();
}

void TrainingView::updateButtons()
{
    const QModelIndex current = m_table->selectionModel()->currentIndex();
    const db::JobRecord* job = m_model->job(current.isValid() ? current.row() : -1);
    const QString status = job ? m_model->status(*job) : QString();
    const JobSchema* schema = job ? findJobSchema(QString::fromStdString(job->kind)) : nullptr;
    m_clone->setEnabled(schema);
    m_resume->setEnabled(schema && schema->field(QStringLiteral("resume")) &&
                         (status == QLatin1String("canceled") ||
                          status == QLatin1String("failed") || status == QLatin1String("lost")));
    m_cancel->setEnabled(status == QLatin1String("running") && job->pid && processAlive(*job->pid));
}

void TrainingView::newJob()
{
    db::Project* project = m_session.project();
    LauncherDialog dialog(project ? &project->connection() : nullptr, this);
    if (dialog.exec() == QDialog::Accepted)
        startJob(dialog.kind(), dialog.config());
}

void TrainingView::cloneJob(bool resume)
{
    const QModelIndex current = m_table->selectionModel()->currentIndex();
    const db::JobRecord* job = m_model->job(current.isValid() ? current.row() : -1);
    if (!job)
        return;
    QJsonObject config = QJsonDocument::fromJson(QByteArray::fromStdString(job->config)).object();
    const QString kind = QString::fromStdString(job->kind);
    const JobSchema* schema = findJobSchema(kind);
    if (!schema)
        return;
    if (resume) {
        QString problem;
        std::optional<QJsonObject> resumed = resumeConfig(*schema, config, &problem);
        if (!resumed) {
            QMessageBox::information(
                this, tr("Resume"), tr("Job #%1 cannot be resumed: %2.").arg(job->id).arg(problem));
            return;
        }
        config = std::move(*resumed);
    }
    db::Project* project = m_session.project();
    LauncherDialog dialog(project ? &project->connection() : nullptr, this);
    dialog.setJob(kind, config);
    if (dialog.exec() == QDialog::Accepted)
        startJob(dialog.kind(), dialog.config());
}

void TrainingView::cancelJob()
{
    const QModelIndex current = m_table->selectionModel()->currentIndex();
    const db::JobRecord* job = m_model->job(current.isValid() ? current.row() : -1);
    if (job && job->pid && !interruptProcess(*job->pid))
        QMessageBox::warning(this, tr("Cancel"),
                             tr("Job #%1 has no running process.").arg(job->id));
}

void TrainingView::startJob(const QString& kind, const QJsonObject& config)
{
    db::Project* project = m_session.project();
    const JobSchema* schema = findJobSchema(kind);
    if (!project || !schema)
        return;
    QString error;
    const qint64 pid = startHeadlessJob(
        m_executable.isEmpty() ? QCoreApplication::applicationFilePath() : m_executable, *schema,
        config, QString::fromStdString(project->file().string()), &error);
    if (!pid)
        QMessageBox::warning(this, tr("Start job"), error);
    QTimer::singleShot(kRefreshMs, this, &TrainingView::refresh);
}

void TrainingView::exportPlot(bool csv)
{
    const QString path =
        QFileDialog::getSaveFileName(this, csv ? tr("Export CSV") : tr("Export PNG"), QString(),
                                     csv ? tr("CSV (*.csv)") : tr("PNG (*.png)"));
    if (path.isEmpty())
        return;
    QString error;
    const bool ok =
        csv ? m_plot->saveCsv(path, &error) : m_plot->savePng(path, {1200, 700}, &error);
    if (!ok)
        QMessageBox::warning(this, tr("Export"), error);
}

} // namespace hp::ui
