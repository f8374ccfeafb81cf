// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/collapsingrow.h"

#include <QEvent>
#include <QHBoxLayout>

#include <algorithm>

namespace hp::ui {

CollapsingRow::CollapsingRow(QWidget* parent)
    : QWidget(parent)
    , m_layout(new QHBoxLayout(this))
{
    m_layout->setContentsMargins(4, 0, 4, 0);
    m_layout->setSpacing(4);
    // The row's minimum is minimumSizeHint(), not the sum of whatever is shown.
    m_layout->setSizeConstraint(QLayout::SetNoConstraint);
}

void CollapsingRow::addWidget(QWidget* widget, int priority, int leadingSpace)
{
    QSpacerItem* gap = nullptr;
    if (leadingSpace > 0) {
        gap = new QSpacerItem(leadingSpace, 0, QSizePolicy::Fixed, QSizePolicy::Minimum);
        m_layout->addItem(gap);
    }
    m_layout->addWidget(widget);
    m_items.push_back({widget, gap, std::max(0, priority), std::max(0, leadingSpace), false});
    fit();
}

void CollapsingRow::addStretch()
{
    m_layout->addStretch(1);
}

bool CollapsingRow::isCollapsed(const QWidget* widget) const
{
    return std::any_of(m_items.begin(), m_items.end(),
                       [widget](const Item& i) { return i.widget == widget && i.collapsed; });
}

int CollapsingRow::maxPriority() const
{
    int p = 0;
    for (const Item& i : m_items)
        p = std::max(p, i.priority);
    return p;
}

int CollapsingRow::neededWidth(int maxPriority) const
{
    const QMargins margins = m_layout->contentsMargins();
    int width = margins.left() + margins.right();
    int shown = 0;
    for (const Item& i : m_items) {
        if (i.priority > maxPriority)
            continue;
        // A leading gap is a layout item of its own, so it adds a spacing too.
        width += i.widget->sizeHint().width() +
                 (i.leadingSpace > 0 ? i.leadingSpace + m_layout->spacing() : 0);
        ++shown;
    }
    return width + m_layout->spacing() * std::max(0, shown - 1);
}

QSize CollapsingRow::sizeHint() const
{
    return {neededWidth(maxPriority()), m_layout->sizeHint().height()};
}

QSize CollapsingRow::minimumSizeHint() const
{
    int height = 0;
    for (const Item& i : m_items)
        height = std::max(height, i.widget->sizeHint().height());
    const QMargins margins = m_layout->contentsMargins();
    return {neededWidth(0), height + margins.top() + margins.bottom()};
}

void CollapsingRow::fit()
{
    // The largest priority level whose items all fit; everything above it collapses.
    int keep = maxPriority();
    while (keep > 0 && neededWidth(keep) > width())
        --keep;
    for (Item& i : m_items) {
        const bool collapse = i.priority > keep;
        if (collapse == i.collapsed)
            continue;
        i.collapsed = collapse;
        i.widget->setVisible(!collapse);
        if (i.gap) {
            i.gap->changeSize(collapse ? 0 : i.leadingSpace, 0, QSizePolicy::Fixed,
                              QSizePolicy::Minimum);
            m_layout->invalidate();
        }
    }
}

void CollapsingRow::resizeEvent(QResizeEvent* event)
{
    QWidget::resizeEvent(event);
    fit();
}

bool CollapsingRow::event(QEvent* event)
{
    // A child's size hint changed (new text): the items that fit may differ.
    if (event->type() == QEvent::LayoutRequest)
        fit();
    return QWidget::event(event);
}

} // namespace hp::ui
