// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/common/messagebar.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QTimer>
#include <QToolButton>

namespace hp::ui {

MessageBar::MessageBar(QWidget* parent)
    : QFrame(parent)
    , m_label(new QLabel(this))
    , m_hideTimer(new QTimer(this))
{
    setObjectName(QStringLiteral("messageBar"));
    setFrameShape(QFrame::StyledPanel);
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(8, 4, 4, 4);
    m_label->setWordWrap(true);
    m_label->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(m_label, 1);
    auto* close = new QToolButton(this);
    close->setText(QStringLiteral("✕"));
    close->setAutoRaise(true);
    close->setToolTip(tr("Dismiss"));
    layout->addWidget(close);
    connect(close, &QToolButton::clicked, this, &QWidget::hide);
    m_hideTimer->setSingleShot(true);
    connect(m_hideTimer, &QTimer::timeout, this, &QWidget::hide);
    hide();
}

void MessageBar::push(Level level, const QString& title, const QString& text)
{
    static const char* const styles[] = {
        "background:#e8f0fb;border:1px solid #9bb8e0;",
        "background:#e6f4e6;border:1px solid #8cc08c;",
        "background:#fdf3dc;border:1px solid #e0c070;",
        "background:#fbe3e3;border:1px solid #e09090;",
    };
    setStyleSheet(QStringLiteral("#messageBar{%1}").arg(QLatin1String(styles[int(level)])));
    m_label->setText(
        QStringLiteral("<b>%1</b> %2").arg(title.toHtmlEscaped(), text.toHtmlEscaped()));
    show();
    if (level == Level::Critical || level == Level::Warning)
        m_hideTimer->stop();
    else
        m_hideTimer->start(6000);
}

QString MessageBar::currentText() const
{
    return m_label->text();
}

} // namespace hp::ui
