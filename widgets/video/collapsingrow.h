// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QWidget>

#include <vector>

class QHBoxLayout;
class QSpacerItem;

namespace hp::ui {

/// A horizontal row of controls that fits narrow windows: optional widgets (priority > 0)
/// are hidden, the highest priority number first, while the row is narrower than their size
/// hints need, and shown again when it widens. Its minimum width is that of the required
/// widgets (priority 0) only, so the optional ones never set a window's minimum size.
/// Widths come from the widgets' size hints; a child's hint change re-fits the row.
/// GUI thread only.
class CollapsingRow : public QWidget {
    Q_OBJECT
public:
    explicit CollapsingRow(QWidget* parent = nullptr);

    /// Appends `widget` (reparented to the row, which owns it). `priority` 0: always shown;
    /// `leadingSpace` pixels of extra gap before it (collapsing with it).
    void addWidget(QWidget* widget, int priority = 0, int leadingSpace = 0);
    /// Appends a stretch that takes the row's free width.
    void addStretch();
    /// Whether `widget` is hidden because the row is too narrow for it.
    bool isCollapsed(const QWidget* widget) const;

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void resizeEvent(QResizeEvent* event) override;
    bool event(QEvent* event) override;

private:
    struct Item {
        QWidget* widget;
        QSpacerItem* gap; ///< the leading gap, owned by the layout; nullptr when none
        int priority;
        int leadingSpace;
        bool collapsed;
    };
    /// Width the items with priority <= `maxPriority` need, in pixels.
    int neededWidth(int maxPriority) const;
    int maxPriority() const;
    void fit();

    QHBoxLayout* m_layout;
    std::vector<Item> m_items;
};

} // namespace hp::ui
