// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QWidget>

class QLabel;
class QGridLayout;

namespace hp::ui {

class ProjectSession;

/// The first page of a project: what it holds (videos, detections, tracks, labels, models,
/// jobs) as large counts, and what to do next. Reloads when the session says data changed.
class ProjectOverview : public QWidget {
    Q_OBJECT
public:
    explicit ProjectOverview(ProjectSession& session, QWidget* parent = nullptr);

    /// Re-reads the counts from the project.
    void reload();
    /// The count shown for a card ("videos", "tracks", ...), for tests.
    QString cardValue(const QString& key) const;

private:
    ProjectSession& m_session;
    QLabel* m_title;
    QLabel* m_subtitle;
    QGridLayout* m_cards;
    QMap<QString, QLabel*> m_values;
};

} // namespace hp::ui
