// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QFrame>

class QLabel;
class QTimer;

namespace hp::ui {

/// A non-modal bar above the central view for asynchronous news (a job failed, an export
/// finished). Errors stay until closed; information hides itself after a few seconds.
class MessageBar : public QFrame {
    Q_OBJECT
public:
    enum class Level { Info, Success, Warning, Critical };

    explicit MessageBar(QWidget* parent = nullptr);

    void push(Level level, const QString& title, const QString& text);
    QString currentText() const;

private:
    QLabel* m_label;
    QTimer* m_hideTimer;
};

} // namespace hp::ui
