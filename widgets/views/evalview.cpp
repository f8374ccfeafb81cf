// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/views/evalview.h"

#include "db/project.h"
#include "widgets/common/projectsession.h"
#include "widgets/plots/evalplot.h"

#include <QApplication>
#include <QClipboard>
#include <QComboBox>
#include <QDesktopServices>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QPushButton>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QUrl>
#include <QVBoxLayout>

namespace hp::ui {
namespace {

constexpr int kRunIdRole = Qt::UserRole;

/// AP in percent with one decimal, as the paper's tables print it; "–" when missing.
QString percent(double ap)
{
    return qIsNaN(ap) ? QStringLiteral("–") : QString::number(100 * ap, 'f', 1);
}

QString signedPercent(double delta)
{
    if (qIsNaN(delta))
        return QStringLiteral("–");
    return (delta >= 0 ? QStringLiteral("+") : QString()) + QString::number(100 * delta, 'f', 1);
}

QString runLabel(const EvalRunView& run)
{
    return QStringLiteral("#%1 %2 (%3)").arg(run.id).arg(run.method, run.split);
}

QTableWidgetItem* cell(const QString& text, const EvalRunView& run, const QString& tip)
{
    auto* item = new QTableWidgetItem(text);
    item->setData(kRunIdRole, run.id);
    item->setToolTip(tip.isEmpty() ? run.sourceText() : tip + QLatin1Char('\n') + run.sourceText());
    item->setFlags(item->flags() & ~Qt::ItemIsEditable);
    return item;
}

QTableWidget* makeTable(QWidget* parent)
{
    auto* t = new QTableWidget(parent);
    t->setSelectionBehavior(QAbstractItemView::SelectRows);
    t->setSelectionMode(QAbstractItemView::SingleSelection);
    t->verticalHeader()->hide();
    t->setContextMenuPolicy(Qt::CustomContextMenu);
    t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    return t;
}

} // namespace

EvalView::EvalView(ProjectSession& session, QWidget* parent)
    : QWidget(parent)
    , m_session(session)
    , m_tabs(new QTabWidget(this))
    , m_compare(new QComboBox(this))
    , m_deltas(makeTable(this))
    , m_plot(new EvalPlot(this))
    , m_status(new QLabel(this))
{
    for (const QString& benchmark : evalBenchmarks()) {
        QTableWidget* table = makeTable(this);
        m_tables.insert(benchmark, table);
        m_tabs->addTab(table, evalBenchmarkTitle(benchmark));
        connect(table, &QTableWidget::currentCellChanged, this,
                [this, benchmark](int row) { showRun(benchmark, row); });
        connect(table, &QWidget::customContextMenuRequested, this,
                [this, table](const QPoint& pos) { showSourceMenu(table, pos); });
    }
    m_deltas->setColumnCount(4);
    m_deltas->setHorizontalHeaderLabels({tr("Category"), tr("A"), tr("B"), tr("B − A")});
    m_compare->setMinimumContentsLength(24);
    auto* refresh = new QPushButton(tr("Refresh"), this);

    auto* bar = new QHBoxLayout;
    bar->addWidget(refresh);
    bar->addWidget(new QLabel(tr("Compare the selected run (A) with:"), this));
    bar->addWidget(m_compare);
    bar->addWidget(m_status, 1);
    auto* lower = new QSplitter(Qt::Horizontal, this);
    lower->addWidget(m_plot);
    lower->addWidget(m_deltas);
    lower->setStretchFactor(0, 3);
    lower->setStretchFactor(1, 1);
    lower->setSizes({900, 320});
    auto* split = new QSplitter(Qt::Vertical, this);
    split->addWidget(m_tabs);
    split->addWidget(lower);
    split->setSizes({260, 400});
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(bar);
    layout->addWidget(split, 1);

    connect(refresh, &QPushButton::clicked, this, &EvalView::reload);
    connect(m_tabs, &QTabWidget::currentChanged, this, [this](int index) {
        const QString benchmark = evalBenchmarks().value(index);
        QTableWidget* table = m_tables.value(benchmark);
        showRun(benchmark, table ? table->currentRow() : -1);
    });
    connect(m_compare, &QComboBox::currentIndexChanged, this, &EvalView::showComparison);
    connect(&m_session, &ProjectSession::projectOpened, this, &EvalView::reload);
    connect(&m_session, &ProjectSession::projectClosed, this, &EvalView::reload);
    connect(&m_session, &ProjectSession::dataChanged, this, [this](const QString& what) {
        if (what == QLatin1String("eval"))
            reload();
    });
}

void EvalView::reload()
{
    m_runs.clear();
    m_current = 0;
    if (db::Project* project = m_session.project()) {
        try {
            for (const QString& benchmark : evalBenchmarks())
                m_runs.insert(benchmark, loadEvalRuns(project->connection(), benchmark));
        } catch (const std::exception& e) {
            m_status->setText(QString::fromUtf8(e.what()));
        }
    }
    int total = 0;
    for (const QString& benchmark : evalBenchmarks()) {
        fillTable(benchmark);
        total += int(m_runs.value(benchmark).size());
        m_tabs->setTabText(int(evalBenchmarks().indexOf(benchmark)),
                           QStringLiteral("%1 (%2)")
                               .arg(evalBenchmarkTitle(benchmark))
                               .arg(m_runs.value(benchmark).size()));
    }
    // Open on the first benchmark that has runs, its newest run selected.
    for (const QString& benchmark : evalBenchmarks()) {
        if (m_runs.value(benchmark).isEmpty())
            continue;
        m_tabs->setCurrentIndex(int(evalBenchmarks().indexOf(benchmark)));
        QTableWidget* table = m_tables.value(benchmark);
        table->selectRow(table->rowCount() - 1);
        showRun(benchmark, table->rowCount() - 1);
        break;
    }
    if (total == 0) {
        m_plot->clear();
        m_deltas->setRowCount(0);
        m_compare->clear();
    }
    m_status->setText(total ? tr("%1 evaluation runs; hover a number for its files, "
                                 "right-click to open them")
                                  .arg(total)
                            : tr("No evaluation runs: store some with `handprobe eval "
                                 "states|roi|gao --project`."));
}

void EvalView::fillTable(const QString& benchmark)
{
    QTableWidget* table = m_tables.value(benchmark);
    const QSignalBlocker block(table);
    const QVector<EvalRunView>& runs = m_runs[benchmark];
    const QVector<EvalColumn> columns = evalColumns(runs);
    const bool mean = benchmark != QLatin1String("roi");
    QStringList headers{tr("Run"), tr("Method"), tr("Split")};
    if (mean)
        headers << tr("mAP");
    for (const EvalColumn& c : columns)
        headers << c.title;
    headers << tr("Created");
    table->clear();
    table->setColumnCount(int(headers.size()));
    table->setHorizontalHeaderLabels(headers);
    table->setRowCount(int(runs.size()));
    for (int r = 0; r < runs.size(); ++r) {
        const EvalRunView& run = runs[r];
        int c = 0;
        table->setItem(r, c++, cell(QString::number(run.id), run, run.error));
        table->setItem(r, c++, cell(run.method, run, run.error));
        table->setItem(r, c++, cell(run.split, run, {}));
        if (mean)
            table->setItem(r, c++, cell(percent(run.mAP), run, tr("mean AP over the categories")));
        for (const EvalColumn& column : columns)
            table->setItem(r, c++,
                           cell(percent(run.value(column)), run,
                                tr("AP of %1 in run #%2").arg(column.title).arg(run.id)));
        table->setItem(r, c++, cell(run.createdAt, run, {}));
    }
}

const EvalRunView* EvalView::findRun(qint64 id) const
{
    for (const QVector<EvalRunView>& runs : m_runs)
        for (const EvalRunView& run : runs)
            if (run.id == id)
                return &run;
    return nullptr;
}

void EvalView::showRun(const QString& benchmark, int row)
{
    const QVector<EvalRunView> runs = m_runs.value(benchmark);
    if (row < 0 || row >= runs.size())
        return;
    m_current = runs[row].id;
    refillCompareChoices();
    showComparison();
}

void EvalView::refillCompareChoices()
{
    const EvalRunView* a = findRun(m_current);
    const qint64 previous = m_compare->currentData().toLongLong();
    const QSignalBlocker block(m_compare);
    m_compare->clear();
    m_compare->addItem(tr("(no second run)"), qint64(0));
    if (!a)
        return;
    for (const EvalRunView& run : m_runs.value(a->benchmark))
        if (run.id != a->id)
            m_compare->addItem(runLabel(run), run.id);
    m_compare->setCurrentIndex(std::max(0, m_compare->findData(previous)));
}

bool EvalView::compare(qint64 a, qint64 b)
{
    const EvalRunView* runA = findRun(a);
    const EvalRunView* runB = b ? findRun(b) : nullptr;
    if (!runA || (b && (!runB || runB->benchmark != runA->benchmark)))
        return false;
    m_tabs->setCurrentIndex(int(evalBenchmarks().indexOf(runA->benchmark)));
    QTableWidget* table = m_tables.value(runA->benchmark);
    const QVector<EvalRunView> runs = m_runs.value(runA->benchmark);
    for (int r = 0; r < runs.size(); ++r)
        if (runs[r].id == a)
            table->selectRow(r); // showRun() follows through currentCellChanged
    m_current = a;
    refillCompareChoices();
    m_compare->setCurrentIndex(std::max(0, m_compare->findData(b)));
    showComparison();
    return true;
}

void EvalView::showComparison()
{
    const EvalRunView* a = findRun(m_current);
    const EvalRunView* b = findRun(m_compare->currentData().toLongLong());
    m_plot->clear();
    m_deltas->setRowCount(0);
    if (!a)
        return;
    const bool roi = a->benchmark == QLatin1String("roi");
    m_plot->setTitle(
        b ? tr("%1: run %2 vs %3").arg(evalBenchmarkTitle(a->benchmark), runLabel(*a), runLabel(*b))
          : tr("%1: run %2").arg(evalBenchmarkTitle(a->benchmark), runLabel(*a)));

    // EPIC-ROI curves of run A, when it stored them (solid 0 % slack, dashed 1 %).
    if (roi && !a->curvesFile.isEmpty()) {
        QVector<RoiCurveData> data;
        QString error;
        if (readRoiCurves(a->curvesFile, &data, &error)) {
            static const QVector<QColor> colours = {Qt::black, QColor(31, 119, 180),
                                                    QColor(255, 127, 14), QColor(44, 160, 44),
                                                    QColor(214, 39, 40)};
            QStringList names;
            QVector<PlotCurve> curves;
            for (const RoiCurveData& c : data) {
                if (!names.contains(c.name))
                    names << c.name;
                curves.push_back(
                    {QStringLiteral("%1 %2").arg(c.name, c.dilation ? QStringLiteral("1%")
                                                                    : QStringLiteral("0%")),
                     c.recall, c.precision, colours[names.indexOf(c.name) % colours.size()],
                     c.dilation != 0});
            }
            m_plot->addCurvePanel(tr("Precision-recall (run #%1)").arg(a->id), tr("recall"),
                                  tr("precision"), curves);
        } else {
            m_status->setText(error);
        }
    }

    // AP per category: A alone or A next to B.
    QVector<EvalColumn> columns = b ? evalColumns({*a, *b}) : evalColumns({*a});
    QStringList categories;
    for (const EvalColumn& c : columns)
        categories << c.title;
    const auto series = [&](const EvalRunView& run, QColor colour) {
        BarSeries s{runLabel(run), {}, colour};
        for (const EvalColumn& c : columns)
            s.values << 100 * run.value(c);
        return s;
    };
    QVector<BarSeries> bars{series(*a, QColor(31, 119, 180))};
    if (b)
        bars << series(*b, QColor(255, 127, 14));
    m_plot->addBarPanel(roi ? tr("AP per category")
                            : tr("AP per category (mAP %1)").arg(percent(a->mAP)),
                        tr("AP (%)"), categories, bars, 100);

    if (!b)
        return;
    const QVector<EvalDelta> deltas = compareEvalRuns(*a, *b);
    m_deltas->setRowCount(int(deltas.size()));
    for (int r = 0; r < deltas.size(); ++r) {
        const EvalDelta& d = deltas[r];
        const QStringList texts{d.column.title, percent(d.a), percent(d.b), signedPercent(d.delta)};
        for (int c = 0; c < texts.size(); ++c) {
            auto* item = new QTableWidgetItem(texts[c]);
            item->setFlags(item->flags() & ~Qt::ItemIsEditable);
            item->setToolTip(c == 2 ? b->sourceText() : a->sourceText());
            if (c == 3 && !qIsNaN(d.delta) && d.delta != 0)
                item->setForeground(d.delta > 0 ? QColor(0, 120, 0) : QColor(180, 0, 0));
            m_deltas->setItem(r, c, item);
        }
    }
}

void EvalView::showSourceMenu(QTableWidget* table, const QPoint& pos)
{
    const QTableWidgetItem* item = table->itemAt(pos);
    const EvalRunView* run = item ? findRun(item->data(kRunIdRole).toLongLong()) : nullptr;
    if (!run || run->sources.isEmpty())
        return;
    QMenu menu(this);
    for (const auto& [name, path] : run->sources) {
        const QFileInfo info(path);
        const QString folder = info.isDir() ? info.absoluteFilePath() : info.absolutePath();
        menu.addAction(tr("Open folder of %1 (%2)").arg(name, folder), this,
                       [folder] { QDesktopServices::openUrl(QUrl::fromLocalFile(folder)); });
        menu.addAction(tr("Copy path of %1").arg(name), this,
                       [path] { QApplication::clipboard()->setText(path); });
    }
    menu.exec(table->viewport()->mapToGlobal(pos));
}

} // namespace hp::ui
