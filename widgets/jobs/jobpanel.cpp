// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/jobs/jobpanel.h"

#include "widgets/jobs/joblistmodel.h"
#include "widgets/jobs/jobrunner.h"

#include <QApplication>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QPainter>
#include <QPushButton>
#include <QStyledItemDelegate>
#include <QTableView>
#include <QVBoxLayout>

namespace hp::ui {
namespace {

/// Draws the progress column as a progress bar.
class ProgressDelegate final : public QStyledItemDelegate {
public:
    using QStyledItemDelegate::QStyledItemDelegate;

    void paint(QPainter* painter, const QStyleOptionViewItem& option,
               const QModelIndex& index) const override
    {
        QStyleOptionProgressBar bar;
        bar.rect = option.rect.adjusted(2, 3, -2, -3);
        bar.minimum = 0;
        bar.maximum = 1000;
        bar.progress = int(index.data(JobListModel::ProgressRole).toDouble() * 1000.0);
        bar.text = index.data().toString();
        bar.textVisible = true;
        bar.state = option.state | QStyle::State_Horizontal;
        QApplication::style()->drawControl(QStyle::CE_ProgressBar, &bar, painter);
    }
};

} // namespace

JobPanel::JobPanel(JobRunner& runner, QWidget* parent)
    : QWidget(parent)
    , m_runner(runner)
    , m_view(new QTableView(this))
    , m_cancel(new QPushButton(tr("Cancel"), this))
    , m_clear(new QPushButton(tr("Clear finished"), this))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    m_view->setModel(runner.model());
    m_view->setItemDelegateForColumn(JobListModel::ProgressColumn, new ProgressDelegate(m_view));
    m_view->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_view->setSelectionMode(QAbstractItemView::SingleSelection);
    m_view->verticalHeader()->hide();
    m_view->horizontalHeader()->setStretchLastSection(true);
    m_view->setColumnWidth(JobListModel::TitleColumn, 220);
    m_view->setColumnWidth(JobListModel::ProgressColumn, 140);
    layout->addWidget(m_view, 1);
    auto* buttons = new QHBoxLayout;
    buttons->addStretch(1);
    buttons->addWidget(m_cancel);
    buttons->addWidget(m_clear);
    layout->addLayout(buttons);

    connect(m_cancel, &QPushButton::clicked, this, [this] {
        const QModelIndex current = m_view->currentIndex();
        if (current.isValid())
            m_runner.cancel(current.data(JobListModel::JobIdRole).toInt());
    });
    connect(m_clear, &QPushButton::clicked, runner.model(), &JobListModel::clearFinished);
    connect(m_view->selectionModel(), &QItemSelectionModel::currentChanged, this,
            &JobPanel::updateButtons);
    connect(runner.model(), &QAbstractItemModel::dataChanged, this, &JobPanel::updateButtons);
    // Queued jobs are listed above the one that starts; the dock is a few rows high.
    connect(&runner, &JobRunner::jobStarted, this, [this](int jobId) {
        if (const int row = m_runner.model()->rowOf(jobId); row >= 0)
            m_view->scrollTo(m_runner.model()->index(row, 0));
    });
    updateButtons();
}

void JobPanel::updateButtons()
{
    const QModelIndex current = m_view->currentIndex();
    const QString status =
        current.isValid() ? current.data(JobListModel::StatusRole).toString() : QString();
    m_cancel->setEnabled(status == QLatin1String("running") || status == QLatin1String("queued"));
}

} // namespace hp::ui
