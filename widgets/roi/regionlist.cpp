// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/roi/regionlist.h"

#include <QPainter>
#include <QPixmap>

namespace hp::ui {

RegionList::RegionList(QWidget* parent)
    : QListWidget(parent)
{
    setSelectionMode(QAbstractItemView::SingleSelection);
    setFocusPolicy(Qt::NoFocus);
    connect(this, &QListWidget::currentRowChanged, this, [this](int row) {
        if (!signalsBlocked())
            Q_EMIT regionSelected(row);
    });
}

QString RegionList::describe(int index, const core::RoiRegion& r)
{
    const QString name =
        r.shape == core::RoiShape::Hand
            ? tr("hand / arm (ignored)")
            : QString::fromUtf8(core::roiCategoryName(r.category).data(),
                                qsizetype(core::roiCategoryName(r.category).size()));
    QString shape = QString::fromUtf8(core::roiShapeName(r.shape).data(),
                                      qsizetype(core::roiShapeName(r.shape).size()));
    if (r.erase)
        shape = tr("eraser");
    QString text = QStringLiteral("#%1 %2").arg(index + 1).arg(name);
    if (!r.action.empty())
        text += QStringLiteral(" · ") + QString::fromStdString(r.action);
    text += QStringLiteral(" · %1, %2 points").arg(shape).arg(r.points.size());
    if (r.shape == core::RoiShape::Polyline || r.shape == core::RoiShape::Brush)
        text += QStringLiteral(", %1 px").arg(r.width);
    return text;
}

void RegionList::setRegions(const std::vector<core::RoiRegion>& regions)
{
    const int selected = currentRow();
    const QSignalBlocker block(this);
    clear();
    for (std::size_t k = 0; k < regions.size(); ++k) {
        const core::RoiRegion& r = regions[k];
        const std::uint32_t rgb =
            core::roiCategoryColor(r.category, r.shape == core::RoiShape::Hand);
        QPixmap swatch(12, 12);
        swatch.fill(QColor(int(rgb >> 16 & 0xff), int(rgb >> 8 & 0xff), int(rgb & 0xff)));
        addItem(new QListWidgetItem(QIcon(swatch), describe(int(k), r)));
    }
    if (selected < count())
        setCurrentRow(selected);
}

void RegionList::selectRegion(int index)
{
    const QSignalBlocker block(this);
    setCurrentRow(index);
}

} // namespace hp::ui
