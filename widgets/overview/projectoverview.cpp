// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/overview/projectoverview.h"

#include "db/project.h"
#include "widgets/common/projectsession.h"

#include <QFrame>
#include <QGridLayout>
#include <QLabel>
#include <QLocale>
#include <QVBoxLayout>

namespace hp::ui {
namespace {

struct Card {
    const char* key;
    const char* title;
    const char* hint;
};

constexpr Card kCards[] = {
    {"videos", "Videos", "import videos DIR"},
    {"frames", "Frames", "frames across all videos"},
    {"detections", "Detections", "import detections --format epic-hoa"},
    {"tracks", "Object tracks", "mine --kind objects"},
    {"hand_tracks", "Hand tracks", "mine --kind hands"},
    {"labels", "State labels", "label crops in the States view"},
    {"roi", "ROI annotations", "draw regions in the ROI view"},
    {"models", "Models", "train states / train acp"},
    {"jobs", "Jobs", "everything run on this project"},
};

} // namespace

ProjectOverview::ProjectOverview(ProjectSession& session, QWidget* parent)
    : QWidget(parent)
    , m_session(session)
    , m_title(new QLabel(this))
    , m_subtitle(new QLabel(this))
    , m_cards(new QGridLayout)
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(24, 20, 24, 20);
    m_title->setObjectName(QStringLiteral("overviewTitle"));
    QFont titleFont = m_title->font();
    titleFont.setPointSizeF(titleFont.pointSizeF() * 1.8);
    titleFont.setBold(true);
    m_title->setFont(titleFont);
    m_subtitle->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_subtitle->setStyleSheet(QStringLiteral("color:#666;"));
    layout->addWidget(m_title);
    layout->addWidget(m_subtitle);
    layout->addSpacing(12);
    layout->addLayout(m_cards);
    layout->addStretch(1);
    m_cards->setSpacing(12);

    int i = 0;
    for (const Card& card : kCards) {
        auto* frame = new QFrame(this);
        frame->setObjectName(QStringLiteral("overviewCard"));
        frame->setFrameShape(QFrame::StyledPanel);
        frame->setStyleSheet(QStringLiteral("#overviewCard{background:palette(base);border:1px "
                                            "solid palette(mid);border-radius:6px;}"));
        auto* v = new QVBoxLayout(frame);
        auto* title = new QLabel(tr(card.title), frame);
        title->setStyleSheet(QStringLiteral("color:#555;font-weight:600;"));
        auto* value = new QLabel(QStringLiteral("–"), frame);
        QFont valueFont = value->font();
        valueFont.setPointSizeF(valueFont.pointSizeF() * 2.2);
        value->setFont(valueFont);
        auto* hint = new QLabel(tr(card.hint), frame);
        hint->setStyleSheet(QStringLiteral("color:#888;"));
        v->addWidget(title);
        v->addWidget(value);
        v->addWidget(hint);
        m_values.insert(QString::fromLatin1(card.key), value);
        m_cards->addWidget(frame, i / 3, i % 3);
        ++i;
    }
    connect(&m_session, &ProjectSession::projectOpened, this, &ProjectOverview::reload);
    connect(&m_session, &ProjectSession::projectClosed, this, &ProjectOverview::reload);
    connect(&m_session, &ProjectSession::dataChanged, this, &ProjectOverview::reload);
    reload();
}

void ProjectOverview::reload()
{
    db::Project* project = m_session.project();
    if (!project) {
        m_title->setText(tr("No project open"));
        m_subtitle->setText(tr("File → New project or File → Open project (Ctrl+O). "
                               "`handprobe demo` builds a ready-made synthetic project."));
        for (QLabel* value : std::as_const(m_values))
            value->setText(QStringLiteral("–"));
        return;
    }
    const db::ProjectInfo info = project->info();
    m_title->setText(QString::fromStdString(info.name));
    m_subtitle->setText(tr("%1 · schema v%2 · %3 participant(s)")
                            .arg(QString::fromStdString(project->file().string()))
                            .arg(info.schemaVersion)
                            .arg(info.participants));
    const QLocale locale;
    const auto set = [&](const char* key, qint64 n) {
        m_values.value(QString::fromLatin1(key))->setText(locale.toString(n));
    };
    set("videos", info.videos);
    set("frames", info.frames);
    set("detections", info.detections);
    set("tracks", info.objectTracks);
    set("hand_tracks", info.handTracks);
    set("labels", info.stateLabels);
    set("roi", info.roiAnnotations);
    set("models", info.models);
    set("jobs", info.jobs);
}

QString ProjectOverview::cardValue(const QString& key) const
{
    const QLabel* label = m_values.value(key);
    return label ? label->text() : QString();
}

} // namespace hp::ui
