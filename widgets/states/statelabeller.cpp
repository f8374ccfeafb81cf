// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/states/statelabeller.h"

#include "core/labels/statelabel.h"
#include "db/project.h"
#include "widgets/states/cropimagesource.h"
#include "widgets/states/cropqueuemodel.h"
#include "widgets/states/videocontextloader.h"

#include <QGridLayout>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QListView>
#include <QPainter>
#include <QPushButton>
#include <QSplitter>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <array>
#include <filesystem>

namespace hp::ui {
namespace {

/// Frames of context either side of the crop's frame (EPIC videos run at 50-60 fps).
constexpr std::array<int, 4> kContextOffsets = {-30, -15, 15, 30};
constexpr int kPropagationMs = 150;

/// `image` scaled into `label` (keeping its aspect), or `placeholder` when null.
void showImage(QLabel* label, const QImage& image, const QString& placeholder)
{
    if (image.isNull()) {
        label->setPixmap({});
        label->setText(placeholder);
        return;
    }
    label->setPixmap(QPixmap::fromImage(
        image.scaled(label->size() - QSize(2, 2), Qt::KeepAspectRatio, Qt::SmoothTransformation)));
}

QLabel* imageLabel(QWidget* parent, int minW, int minH)
{
    auto* l = new QLabel(parent);
    l->setAlignment(Qt::AlignCenter);
    l->setMinimumSize(minW, minH);
    l->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
    l->setStyleSheet(QStringLiteral("QLabel { background: #202024; color: #aaa; }"));
    return l;
}

} // namespace

StateLabeller::StateLabeller(db::Project& project, AnnotationStore& store, QUndoStack& stack,
                             const QString& annotator, QWidget* parent)
    : QWidget(parent)
    , m_project(project)
    , m_store(store)
    , m_stack(stack)
    , m_editor(project.connection(), annotator.toStdString())
    , m_images(std::make_unique<CropImageSource>(project))
    , m_model(new CropQueueModel(
          project.connection(), [this](const db::StateCropRecord& c) { return m_images->crop(c); },
          this))
    , m_list(new QListView(this))
    , m_crop(imageLabel(this, 240, 240))
    , m_frame(imageLabel(this, 320, 180))
    , m_info(new QLabel(this))
    , m_buttonBox(new QWidget(this))
    , m_buttonLayout(new QHBoxLayout(m_buttonBox))
    , m_reviewBar(new QWidget(this))
    , m_comment(new QLineEdit(m_reviewBar))
    , m_reviewInfo(new QLabel(m_reviewBar))
    , m_loader(new VideoContextLoader(this))
{
    m_list->setModel(m_model);
    m_list->setSelectionMode(QAbstractItemView::ExtendedSelection);
    m_list->setUniformItemSizes(true);
    m_list->installEventFilter(this);
    setGridMode(false);

    auto* contextRow = new QHBoxLayout;
    for (std::size_t k = 0; k < kContextOffsets.size(); ++k) {
        m_context.push_back(imageLabel(this, 80, 45));
        contextRow->addWidget(m_context.back());
    }
    auto* images = new QGridLayout;
    images->addWidget(m_crop, 0, 0, 2, 1);
    images->addWidget(m_frame, 0, 1);
    images->addLayout(contextRow, 1, 1);
    images->setColumnStretch(0, 2);
    images->setColumnStretch(1, 3);
    images->setRowStretch(0, 3);
    images->setRowStretch(1, 1);

    m_buttonLayout->setContentsMargins(0, 0, 0, 0);
    auto* reviewLayout = new QHBoxLayout(m_reviewBar);
    reviewLayout->setContentsMargins(0, 0, 0, 0);
    auto* accept = new QPushButton(tr("Accept [Return]"), m_reviewBar);
    auto* reject = new QPushButton(tr("Reject [Del]"), m_reviewBar);
    m_comment->setPlaceholderText(tr("Review comment (sent with Reject)"));
    reviewLayout->addWidget(m_reviewInfo);
    reviewLayout->addWidget(m_comment, 1);
    reviewLayout->addWidget(accept);
    reviewLayout->addWidget(reject);
    connect(accept, &QPushButton::clicked, this, &StateLabeller::acceptAndNext);
    connect(reject, &QPushButton::clicked, this, &StateLabeller::rejectCurrent);
    m_reviewBar->setVisible(false);

    auto* right = new QWidget(this);
    auto* rightLayout = new QVBoxLayout(right);
    rightLayout->setContentsMargins(0, 0, 0, 0);
    rightLayout->addLayout(images, 1);
    m_info->setWordWrap(true);
    m_info->setTextInteractionFlags(Qt::TextSelectableByMouse);
    rightLayout->addWidget(m_info);
    rightLayout->addWidget(m_buttonBox);
    rightLayout->addWidget(m_reviewBar);
    auto* hint = new QLabel(tr("Keys: state keys toggle · Return accept and next · Backspace "
                               "back · U next unlabelled · G grid · L propagate along track "
                               "(Esc stops) · Ctrl+Z undo"),
                            this);
    hint->setWordWrap(true);
    hint->setStyleSheet(QStringLiteral("color: gray;"));
    rightLayout->addWidget(hint);

    auto* split = new QSplitter(this);
    split->addWidget(m_list);
    split->addWidget(right);
    split->setStretchFactor(0, 1);
    split->setStretchFactor(1, 3);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(split);

    connect(m_list->selectionModel(), &QItemSelectionModel::currentChanged, this,
            [this] { showCurrent(); });
    connect(m_model, &QAbstractItemModel::modelReset, this, [this] {
        m_buttonCategory.clear(); // the schema may have changed
        if (m_model->rowCount() > 0)
            selectRow(0);
        else
            showCurrent();
    });
    connect(m_model, &QAbstractItemModel::dataChanged, this,
            [this](const QModelIndex& a, const QModelIndex& b) {
                const int r = m_list->currentIndex().row();
                if (r >= a.row() && r <= b.row())
                    showCurrent();
            });
    connect(&m_store, &AnnotationStore::labelsChanged, m_model, &CropQueueModel::refreshCrops);
    connect(m_loader, &VideoContextLoader::frameLoaded, this,
            [this](std::int64_t frameNumber, const QImage& image) {
                const int row = m_list->currentIndex().row();
                if (row < 0 || row >= m_model->rowCount() ||
                    m_model->row(row).crop.id != m_videoCrop)
                    return;
                m_videoFrames[frameNumber] = image;
                showImages(m_model->row(row).crop);
            });
    m_propagation.setInterval(kPropagationMs);
    connect(&m_propagation, &QTimer::timeout, this, &StateLabeller::propagateStep);
    setFocusPolicy(Qt::StrongFocus);
}

StateLabeller::~StateLabeller() = default;

qint64 StateLabeller::currentCrop() const
{
    const QModelIndex i = m_list->currentIndex();
    return i.isValid() ? i.data(CropQueueModel::CropIdRole).toLongLong() : 0;
}

void StateLabeller::selectRow(int row)
{
    if (row < 0 || row >= m_model->rowCount())
        return;
    const QModelIndex i = m_model->index(row);
    m_list->selectionModel()->setCurrentIndex(i, QItemSelectionModel::ClearAndSelect);
    m_list->scrollTo(i);
}

void StateLabeller::setGridMode(bool grid)
{
    m_grid = grid;
    m_list->setViewMode(grid ? QListView::IconMode : QListView::ListMode);
    m_list->setResizeMode(QListView::Adjust);
    m_list->setMovement(QListView::Static);
    m_list->setWrapping(grid);
    m_list->setIconSize(grid ? QSize(96, 96) : QSize(40, 40));
    m_list->setGridSize(grid ? QSize(112, 136) : QSize());
    m_list->setSpacing(grid ? 4 : 1);
}

void StateLabeller::setReviewMode(bool review)
{
    m_review = review;
    m_reviewBar->setVisible(review);
    if (review) {
        // Reviews start at the first pending label.
        if (const int r = m_model->nextPending(-1); r >= 0)
            selectRow(r);
    }
    showCurrent();
}

std::vector<qint64> StateLabeller::selectedCrops() const
{
    std::vector<qint64> out;
    for (const QModelIndex& i : m_list->selectionModel()->selectedIndexes())
        out.push_back(i.data(CropQueueModel::CropIdRole).toLongLong());
    const qint64 current = currentCrop();
    if (current && std::find(out.begin(), out.end(), current) == out.end())
        out.push_back(current);
    std::sort(out.begin(), out.end());
    return out;
}

void StateLabeller::push(std::vector<LabelChange> changes, const QString& label)
{
    if (changes.empty())
        return;
    m_stack.push(new LabelEditCommand(m_store, std::move(changes), label));
}

bool StateLabeller::pressState(const QString& stateText)
{
    const std::string state = stateText.toStdString();
    const std::vector<qint64> crops = selectedCrops();
    std::vector<LabelChange> changes;
    if (crops.size() == 1) {
        if (auto c = m_editor.pressState(crops[0], state))
            changes.push_back(std::move(*c));
    } else if (!crops.empty()) {
        // Many crops take the result of the key on the current crop, so they end up equal.
        const qint64 current = currentCrop();
        const int row = m_model->rowOf(current);
        const auto& r = m_model->row(row);
        const std::vector<std::string> order = m_editor.applicableStates(r.crop.category);
        if (std::find(order.begin(), order.end(), state) == order.end())
            return false;
        const std::vector<std::string> now =
            r.label ? core::parseStateList(r.label->states) : std::vector<std::string>();
        const std::vector<std::string> target = core::toggleState(now, state, order);
        for (const qint64 id : crops)
            if (auto c = m_editor.setStates(id, target))
                changes.push_back(std::move(*c));
    }
    if (changes.empty())
        return false;
    push(std::move(changes), tr("Label %1").arg(stateText));
    return true;
}

void StateLabeller::acceptAndNext()
{
    const int row = m_list->currentIndex().row();
    if (m_review) {
        const qint64 labelId =
            row >= 0 ? m_model->index(row).data(CropQueueModel::LabelIdRole).toLongLong() : 0;
        if (labelId)
            if (auto c = m_editor.review(labelId, db::ReviewStatus::Accepted, {}))
                push({std::move(*c)}, tr("Accept label"));
        if (const int r = m_model->nextPending(row); r >= 0)
            selectRow(r);
        return;
    }
    next();
}

void StateLabeller::rejectCurrent()
{
    const int row = m_list->currentIndex().row();
    const qint64 labelId =
        row >= 0 ? m_model->index(row).data(CropQueueModel::LabelIdRole).toLongLong() : 0;
    if (!labelId)
        return;
    if (auto c =
            m_editor.review(labelId, db::ReviewStatus::Rejected, m_comment->text().toStdString()))
        push({std::move(*c)}, tr("Reject label"));
    m_comment->clear();
    if (const int r = m_model->nextPending(row); r >= 0)
        selectRow(r);
}

void StateLabeller::next()
{
    selectRow(std::min(m_list->currentIndex().row() + 1, m_model->rowCount() - 1));
}

void StateLabeller::previous()
{
    selectRow(std::max(m_list->currentIndex().row() - 1, 0));
}

bool StateLabeller::nextUnlabelled()
{
    const int r = m_model->nextUnlabelled(m_list->currentIndex().row());
    if (r < 0)
        return false;
    selectRow(r);
    return true;
}

void StateLabeller::startPropagation()
{
    const int row = m_list->currentIndex().row();
    if (row < 0)
        return;
    const db::CropQueueRow& r = m_model->row(row);
    if (r.crop.trackKey.empty() || !r.label)
        return;
    m_propagatedStates = r.label->states;
    m_propagatedTrack = r.crop.trackKey;
    m_propagation.start();
    showCurrent();
}

void StateLabeller::stopPropagation()
{
    m_propagation.stop();
    showCurrent();
}

void StateLabeller::propagateStep()
{
    const qint64 current = currentCrop();
    const auto crops = db::LabelRepository(m_project.connection()).trackCrops(m_propagatedTrack);
    const auto at = std::find_if(crops.begin(), crops.end(),
                                 [&](const db::StateCropRecord& c) { return c.id == current; });
    if (at == crops.end() || at + 1 == crops.end()) {
        stopPropagation();
        return;
    }
    const db::StateCropRecord& target = *(at + 1);
    if (auto c = m_editor.setStates(target.id, core::parseStateList(m_propagatedStates)))
        push({std::move(*c)}, tr("Propagate %1").arg(QString::fromStdString(m_propagatedStates)));
    const int row = m_model->rowOf(target.id);
    if (row < 0) {
        // The next crop of the track is filtered out of the queue: nothing left to show.
        stopPropagation();
        return;
    }
    selectRow(row);
}

bool StateLabeller::handleKey(int key, Qt::KeyboardModifiers modifiers, const QString& keyText)
{
    if (modifiers & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier))
        return false;
    if (m_propagation.isActive()) {
        // Any key stops propagation; Esc only stops it.
        stopPropagation();
        if (key == Qt::Key_Escape)
            return true;
    }
    switch (key) {
    case Qt::Key_Return:
    case Qt::Key_Enter:
        acceptAndNext();
        return true;
    case Qt::Key_Backspace:
        previous();
        return true;
    case Qt::Key_Delete:
        if (m_review)
            rejectCurrent();
        return m_review;
    case Qt::Key_Escape:
        return false;
    default:
        break;
    }
    const QString upper = keyText.toUpper();
    if (upper.size() != 1)
        return false;
    const int row = m_list->currentIndex().row();
    if (row >= 0) {
        for (const db::StateSchemaEntry& e :
             db::LabelRepository(m_project.connection()).schemaFor(m_model->row(row).crop.category))
            if (QString::fromStdString(e.shortcut).toUpper() == upper)
                return pressState(QString::fromStdString(e.state)) || true;
    }
    if (upper == QLatin1String("U"))
        return nextUnlabelled() || true;
    if (upper == QLatin1String("G")) {
        setGridMode(!m_grid);
        return true;
    }
    if (upper == QLatin1String("L")) {
        startPropagation();
        return true;
    }
    return false;
}

bool StateLabeller::eventFilter(QObject* watched, QEvent* event)
{
    if (watched == m_list && event->type() == QEvent::KeyPress) {
        auto* k = static_cast<QKeyEvent*>(event);
        if (handleKey(k->key(), k->modifiers(), k->text()))
            return true;
    }
    return QWidget::eventFilter(watched, event);
}

void StateLabeller::keyPressEvent(QKeyEvent* event)
{
    if (!handleKey(event->key(), event->modifiers(), event->text()))
        QWidget::keyPressEvent(event);
}

void StateLabeller::resizeEvent(QResizeEvent* event)
{
    QWidget::resizeEvent(event);
    showCurrent();
}

void StateLabeller::showImages(const db::StateCropRecord& crop)
{
    const std::int64_t n = crop.frameNumber.value_or(0);
    std::vector<std::int64_t> numbers{n};
    for (const int offset : kContextOffsets)
        numbers.push_back(n + offset);
    std::vector<QImage> frames;
    for (const std::int64_t k : numbers)
        frames.push_back(n ? m_images->frame(crop.videoCode, k) : QImage());
    QString missing = tr("full frame not available");
    if (n && frames.front().isNull()) {
        if (const std::filesystem::path file = m_images->videoFile(crop.videoCode); !file.empty()) {
            if (m_videoCrop != crop.id) { // decode this crop's frames once, off the GUI thread
                m_videoCrop = crop.id;
                m_videoFrames.clear();
                m_loader->load(
                    QString::fromStdString(file.string()),
                    QString::fromStdString((m_project.dataDir() / "video-index").string()),
                    numbers);
            }
            for (std::size_t k = 0; k < numbers.size(); ++k)
                if (const auto it = m_videoFrames.find(numbers[k]); it != m_videoFrames.end())
                    frames[k] = it->second;
            missing = tr("decoding frame %1…").arg(n);
        }
    }
    m_frameImage = frames.front();
    m_cropImage = m_images->crop(crop);
    if (m_cropImage.isNull())
        m_cropImage = CropImageSource::cutCrop(m_frameImage, crop);
    showImage(m_crop, m_cropImage, QString::fromStdString(crop.category) + tr("\n(no image)"));
    if (!m_frameImage.isNull() && crop.box) {
        QPainter p(&m_frameImage);
        p.setPen(QPen(QColor(255, 200, 0), std::max(2, m_frameImage.width() / 300)));
        const auto& b = *crop.box;
        p.drawRect(QRect(QPoint(int(b[0]), int(b[1])), QPoint(int(b[2]), int(b[3]))));
    }
    showImage(m_frame, m_frameImage, missing);
    m_contextImages.assign(frames.begin() + 1, frames.end());
    for (std::size_t k = 0; k < m_context.size(); ++k)
        showImage(m_context[k], m_contextImages[k], QString::asprintf("%+d", kContextOffsets[k]));
}

QImage StateLabeller::contextImage(int k) const
{
    return k >= 0 && k < int(m_contextImages.size()) ? m_contextImages[std::size_t(k)] : QImage();
}

void StateLabeller::rebuildButtons(const std::string& category)
{
    if (category == m_buttonCategory && !category.empty())
        return;
    m_buttonCategory = category;
    for (QPushButton* b : m_buttons)
        delete b;
    m_buttons.clear();
    for (const db::StateSchemaEntry& e :
         db::LabelRepository(m_project.connection()).schemaFor(category)) {
        auto* b = new QPushButton(QStringLiteral("%1 [%2]").arg(QString::fromStdString(e.state),
                                                                QString::fromStdString(e.shortcut)),
                                  m_buttonBox);
        b->setCheckable(true);
        b->setFocusPolicy(Qt::NoFocus);
        b->setProperty("state", QString::fromStdString(e.state));
        connect(b, &QPushButton::clicked, this,
                [this, state = QString::fromStdString(e.state)] { pressState(state); });
        m_buttonLayout->addWidget(b);
        m_buttons.push_back(b);
    }
}

void StateLabeller::showCurrent()
{
    const int row = m_list->currentIndex().row();
    if (row < 0 || row >= m_model->rowCount()) {
        m_info->setText(m_model->rowCount() ? tr("Select a crop.")
                                            : tr("No crops match the filter. Import EPIC-STATES "
                                                 "(handprobe import epic-states) or mine "
                                                 "tracks to fill the queue."));
        showImage(m_crop, {}, tr("no crop"));
        showImage(m_frame, {}, QString());
        for (QLabel* l : m_context)
            showImage(l, {}, QString());
        m_cropImage = m_frameImage = QImage();
        m_contextImages.clear();
        m_loader->clear();
        m_videoCrop = 0;
        rebuildButtons({});
        return;
    }
    const db::CropQueueRow& r = m_model->row(row);
    rebuildButtons(r.crop.category);
    const std::vector<std::string> states =
        r.label ? core::parseStateList(r.label->states) : std::vector<std::string>();
    for (QPushButton* b : m_buttons)
        b->setChecked(std::find(states.begin(), states.end(),
                                b->property("state").toString().toStdString()) != states.end());
    showImages(r.crop);
    QString info =
        QStringLiteral("<b>%1</b> · %2 · %3 · %4")
            .arg(QString::fromStdString(r.crop.file).toHtmlEscaped(),
                 QString::fromStdString(r.crop.category),
                 QString::fromStdString(r.crop.participant),
                 QString::fromStdString(r.crop.split.empty() ? "no split" : r.crop.split));
    if (!r.crop.trackKey.empty())
        info += tr(" · track %1").arg(QString::fromStdString(r.crop.trackKey).toHtmlEscaped());
    info += QStringLiteral("<br>") +
            (r.label && !r.label->states.empty()
                 ? tr("Label: <b>%1</b> by %2 at %3 (%4 label(s))")
                       .arg(QString::fromStdString(r.label->states),
                            QString::fromStdString(r.label->annotator).toHtmlEscaped(),
                            QString::fromStdString(r.label->labelledAt))
                       .arg(r.labelCount)
                 : tr("Unlabelled"));
    if (m_propagation.isActive())
        info += tr("<br><b>Propagating '%1' along the track (Esc stops)</b>")
                    .arg(QString::fromStdString(m_propagatedStates));
    m_info->setText(info);
    if (r.label) {
        QString review = QString::fromStdString(std::string(db::reviewStatusName(r.label->review)));
        if (!r.label->reviewer.empty())
            review += tr(" by %1").arg(QString::fromStdString(r.label->reviewer).toHtmlEscaped());
        if (!r.label->reviewComment.empty())
            review += QStringLiteral(": ") +
                      QString::fromStdString(r.label->reviewComment).toHtmlEscaped();
        m_reviewInfo->setText(tr("Review: %1").arg(review));
    } else {
        m_reviewInfo->setText(tr("Review: no label"));
    }
    Q_EMIT currentChanged(r.crop.id);
}

} // namespace hp::ui
