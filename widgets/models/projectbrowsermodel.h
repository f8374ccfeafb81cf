// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QAbstractItemModel>
#include <QString>

#include <vector>

namespace hp::db {
class Connection;
}

namespace hp::ui {

/// Participants and their videos as a two-level tree, loaded with one query so that projects
/// with hundreds of videos open at once.
class ProjectBrowserModel : public QAbstractItemModel {
    Q_OBJECT
public:
    enum Role {
        KindRole = Qt::UserRole + 1, ///< QString: "participant" or "video"
        VideoIdRole,                 ///< qint64: videos.id (video rows only)
        CodeRole,                    ///< QString: 'P01' or 'P01_11'
    };

    explicit ProjectBrowserModel(QObject* parent = nullptr);

    /// Re-reads participants and videos from the project.
    void reload(db::Connection& connection);
    void clear();

    QModelIndex index(int row, int column, const QModelIndex& parent = {}) const override;
    QModelIndex parent(const QModelIndex& child) const override;
    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation,
                        int role = Qt::DisplayRole) const override;

    /// The index of a video row, invalid when absent.
    QModelIndex findVideo(qint64 videoId) const;

private:
    struct Video {
        qint64 id;
        QString code;
        qint64 frames;
        double fps;
        QString size;
    };
    struct Participant {
        QString code;
        std::vector<Video> videos;
    };
    // Internal ids: 0 for participant rows, participant row + 1 for video rows.
    std::vector<Participant> m_participants;
};

} // namespace hp::ui
