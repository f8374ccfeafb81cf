// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QWidget>

class QTableView;
class QPushButton;

namespace hp::ui {

class JobRunner;

/// The job dock: every job of the session with a progress bar, stage, rate and ETA; Cancel
/// for the selected job and Clear for finished ones. Failed jobs keep their error visible.
/// Newest first; a job that starts is scrolled into view (the selection is left alone).
class JobPanel : public QWidget {
    Q_OBJECT
public:
    explicit JobPanel(JobRunner& runner, QWidget* parent = nullptr);

    QTableView* view() const noexcept { return m_view; }

private:
    void updateButtons();

    JobRunner& m_runner;
    QTableView* m_view;
    QPushButton* m_cancel;
    QPushButton* m_clear;
};

} // namespace hp::ui
