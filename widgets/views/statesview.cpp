// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/views/statesview.h"

#include "db/labelrepository.h"
#include "db/project.h"
#include "widgets/commands/annotationstore.h"
#include "widgets/common/projectsession.h"
#include "widgets/states/cropqueuemodel.h"
#include "widgets/states/schemaeditor.h"
#include "widgets/states/statelabeller.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QSplitter>
#include <QTabWidget>
#include <QToolButton>
#include <QTreeWidget>
#include <QUndoStack>
#include <QUndoView>
#include <QVBoxLayout>

#include <array>

namespace hp::ui {
namespace {

QComboBox* filterCombo(QWidget* parent, const QString& any)
{
    auto* c = new QComboBox(parent);
    c->addItem(any, QString());
    c->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    return c;
}

} // namespace

StatesView::StatesView(ProjectSession& session, QWidget* parent)
    : QWidget(parent)
    , m_session(session)
    , m_stack(new QUndoStack(this))
    , m_body(new QWidget(this))
    , m_category(filterCombo(this, tr("All categories")))
    , m_participant(filterCombo(this, tr("All participants")))
    , m_split(filterCombo(this, tr("All splits")))
    , m_track(new QLineEdit(this))
    , m_labelled(new QComboBox(this))
    , m_review(new QComboBox(this))
    , m_reviewMode(new QCheckBox(tr("Reviewer mode"), this))
    , m_grid(new QCheckBox(tr("Grid"), this))
    , m_side(new QTabWidget(this))
    , m_progress(new QTreeWidget(this))
    , m_history(new QUndoView(m_stack, this))
{
    m_track->setPlaceholderText(tr("track"));
    m_track->setClearButtonEnabled(true);
    m_labelled->addItems({tr("Labelled or not"), tr("Labelled"), tr("Unlabelled")});
    m_review->addItems({tr("Any review"), tr("Pending"), tr("Accepted"), tr("Rejected")});

    auto* undo = m_stack->createUndoAction(this, tr("Undo"));
    undo->setShortcut(QKeySequence::Undo);
    undo->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    auto* redo = m_stack->createRedoAction(this, tr("Redo"));
    redo->setShortcuts({QKeySequence(QStringLiteral("Ctrl+Shift+Z")), QKeySequence::Redo});
    redo->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    addAction(undo);
    addAction(redo);
    auto* undoButton = new QToolButton(this);
    undoButton->setDefaultAction(undo);
    auto* redoButton = new QToolButton(this);
    redoButton->setDefaultAction(redo);

    auto* bar = new QHBoxLayout;
    for (QWidget* w : std::initializer_list<QWidget*>{m_category, m_participant, m_split, m_track,
                                                      m_labelled, m_review})
        bar->addWidget(w);
    bar->addStretch(1);
    bar->addWidget(m_reviewMode);
    bar->addWidget(m_grid);
    bar->addWidget(undoButton);
    bar->addWidget(redoButton);
    auto* neighbours = new QToolButton(this);
    neighbours->setText(tr("Neighbours"));
    neighbours->setToolTip(tr("Show the nearest neighbours of the current crop"));
    bar->addWidget(neighbours);
    connect(neighbours, &QToolButton::clicked, this, [this] {
        if (!m_labeller || !m_session.project())
            return;
        if (const auto crop = db::LabelRepository(m_session.project()->connection())
                                  .crop(m_labeller->currentCrop()))
            Q_EMIT neighboursRequested(QString::fromStdString(crop->file));
    });

    m_progress->setHeaderLabels(
        {tr("Category / state"), tr("Crops"), tr("Labelled"), tr("Accepted"), tr("Rejected")});
    m_progress->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_progress->setRootIsDecorated(true);
    m_history->setEmptyLabel(tr("<opened>"));
    m_side->addTab(m_progress, tr("Progress"));
    m_side->addTab(m_history, tr("History"));

    auto* bodyLayout = new QVBoxLayout(m_body);
    bodyLayout->setContentsMargins(0, 0, 0, 0);
    auto* split = new QSplitter(this);
    split->addWidget(m_body);
    split->addWidget(m_side);
    split->setStretchFactor(0, 4);
    split->setStretchFactor(1, 1);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(bar);
    layout->addWidget(split, 1);

    for (QComboBox* c : {m_category, m_participant, m_split, m_labelled, m_review})
        connect(c, &QComboBox::currentIndexChanged, this, &StatesView::applyFilter);
    connect(m_track, &QLineEdit::editingFinished, this, &StatesView::applyFilter);
    connect(m_reviewMode, &QCheckBox::toggled, this, [this](bool on) {
        if (m_labeller)
            m_labeller->setReviewMode(on);
    });
    connect(m_grid, &QCheckBox::toggled, this, [this](bool on) {
        if (m_labeller)
            m_labeller->setGridMode(on);
    });
    connect(&m_session, &ProjectSession::projectOpened, this, &StatesView::onProjectOpened);
    connect(&m_session, &ProjectSession::projectClosed, this, &StatesView::onProjectClosed);
    connect(&m_session, &ProjectSession::dataChanged, this, [this](const QString& what) {
        if (what == QLatin1String("labels") && m_labeller) {
            refreshFilterChoices();
            m_labeller->model()->reload();
        }
    });
    m_annotator = qEnvironmentVariable("USER", QStringLiteral("annotator"));
    if (m_session.project())
        onProjectOpened();
    else
        onProjectClosed();
}

StatesView::~StatesView() = default;

void StatesView::setAnnotator(const QString& name)
{
    m_annotator = name;
    if (m_labeller)
        m_labeller->editor().setAnnotator(name.toStdString());
}

void StatesView::onProjectClosed()
{
    m_stack->clear();
    delete m_labeller;
    m_labeller = nullptr;
    delete m_store;
    m_store = nullptr;
    if (m_schema) {
        m_side->removeTab(m_side->indexOf(m_schema));
        delete m_schema;
        m_schema = nullptr;
    }
    m_progress->clear();
}

void StatesView::onProjectOpened()
{
    onProjectClosed();
    db::Project& project = *m_session.project();
    m_store = new AnnotationStore(project.connection(), this);
    m_labeller = new StateLabeller(project, *m_store, *m_stack, m_annotator, m_body);
    m_body->layout()->addWidget(m_labeller);
    m_labeller->setGridMode(m_grid->isChecked());
    m_schema = new SchemaEditor(project.connection(), m_side);
    m_side->addTab(m_schema, tr("Schema"));
    connect(m_store, &AnnotationStore::labelsChanged, this, &StatesView::refreshProgress);
    connect(m_store, &AnnotationStore::editFailed, this, [this](const QString& message) {
        QMessageBox::warning(this, tr("Edit not saved"), message);
    });
    connect(m_schema, &SchemaEditor::schemaChanged, this, [this] {
        // The buttons are rebuilt for the new schema on the next crop shown.
        m_labeller->model()->reload();
    });
    refreshFilterChoices();
    applyFilter();
    m_labeller->setReviewMode(m_reviewMode->isChecked());
    refreshProgress();
}

void StatesView::refreshFilterChoices()
{
    if (!m_session.project())
        return;
    db::LabelRepository repo(m_session.project()->connection());
    const std::pair<QComboBox*, const char*> filters[] = {
        {m_category, "category"}, {m_participant, "participant"}, {m_split, "split"}};
    for (const auto& [combo, column] : filters) {
        const QSignalBlocker block(combo);
        const QString current = combo->currentData().toString();
        while (combo->count() > 1)
            combo->removeItem(1);
        for (const std::string& v : repo.distinctValues(column))
            if (!v.empty())
                combo->addItem(QString::fromStdString(v), QString::fromStdString(v));
        combo->setCurrentIndex(std::max(0, combo->findData(current)));
    }
}

void StatesView::applyFilter()
{
    if (!m_labeller)
        return;
    db::CropFilter f;
    f.category = m_category->currentData().toString().toStdString();
    f.participant = m_participant->currentData().toString().toStdString();
    f.split = m_split->currentData().toString().toStdString();
    f.trackKey = m_track->text().trimmed().toStdString();
    f.labelled = std::array{db::CropFilter::Labelled::Any, db::CropFilter::Labelled::Yes,
                            db::CropFilter::Labelled::No}[std::size_t(m_labelled->currentIndex())];
    if (m_review->currentIndex() > 0)
        f.review =
            std::array{db::ReviewStatus::Pending, db::ReviewStatus::Accepted,
                       db::ReviewStatus::Rejected}[std::size_t(m_review->currentIndex() - 1)];
    m_labeller->model()->setFilter(std::move(f));
    m_labeller->queueView()->setFocus();
}

void StatesView::refreshProgress()
{
    if (!m_session.project())
        return;
    m_progress->clear();
    const auto counts = db::LabelRepository(m_session.project()->connection()).progress();
    std::int64_t crops = 0, labelled = 0;
    for (const auto& [category, c] : counts) {
        auto* item = new QTreeWidgetItem(
            m_progress, {QString::fromStdString(category), QString::number(c.crops),
                         QString::number(c.labelled), QString::number(c.accepted),
                         QString::number(c.rejected)});
        for (const auto& [state, n] : c.states)
            new QTreeWidgetItem(item, {QString::fromStdString(state), {}, QString::number(n)});
        crops += c.crops;
        labelled += c.labelled;
    }
    m_side->setTabText(0, tr("Progress %1/%2").arg(labelled).arg(crops));
}

} // namespace hp::ui
