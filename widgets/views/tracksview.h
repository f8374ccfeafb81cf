// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QSpinBox;
class QTableView;

namespace hp::ui {

class ProjectSession;
class TrackFilmstrip;
class TrackFilterProxy;
class TrackPlot;
class TrackTableModel;
struct TrackTable;
class VideoPlayer;

/// The track inspector: every mined object track of the project in a sortable, filterable
/// table (video, minimum length, with a hand, search), and for the selected track its video
/// at the track (highlighted), the filmstrip of object crops over hand crops, and the plots of
/// box size and hand motion. The table loads in one query off the GUI thread when a project
/// opens (and when "tracks" change). GUI thread only.
class TracksView : public QWidget {
    Q_OBJECT
public:
    explicit TracksView(ProjectSession& session, QWidget* parent = nullptr);
    ~TracksView() override;

    /// Selects track `trackId` in the table (clearing filters that hide it); false if absent.
    bool selectTrack(qint64 trackId);
    /// The selected track's id, 0 when none.
    qint64 selectedTrack() const noexcept { return m_track; }

    TrackTableModel* model() const noexcept { return m_model; }
    TrackFilterProxy* proxy() const noexcept { return m_proxy; }
    QTableView* table() const noexcept { return m_table; }
    VideoPlayer* player() const noexcept { return m_player; }
    TrackFilmstrip* filmstrip() const noexcept { return m_filmstrip; }
    TrackPlot* plot() const noexcept { return m_plot; }
    /// True while the track table is loading.
    bool isLoading() const noexcept { return m_loading; }

    /// Replaces the table's rows (what the background load delivers; tests).
    void setTable(TrackTable table);

Q_SIGNALS:
    /// The table finished loading (rows are in the model).
    void tableLoaded();
    /// The selected track's video, annotations and crops are shown.
    void trackShown(qint64 trackId);
    /// A track was double-clicked (or Enter pressed on it): show it in the browser.
    void browseRequested(qint64 videoId, qint64 frame, qint64 trackId);

protected:
    /// The first track is shown once the view is visible and nothing is selected yet.
    void showEvent(QShowEvent* event) override;

private:
    void reload();
    void selectFirst();
    /// `hpLoading` (waited for by --screenshot): the table or the selected track is loading.
    void updateBusy();
    void onCurrentChanged();
    void showTrack(int sourceRow);
    void refreshInspector();
    void refreshCount();

    ProjectSession& m_session;
    TrackTableModel* m_model;
    TrackFilterProxy* m_proxy;
    QTableView* m_table;
    QComboBox* m_videoFilter;
    QSpinBox* m_minLength;
    QCheckBox* m_handsOnly;
    QLineEdit* m_search;
    QLabel* m_count;
    QLabel* m_trackTitle;
    VideoPlayer* m_player;
    TrackFilmstrip* m_filmstrip;
    TrackPlot* m_plot;
    qint64 m_track = 0;
    qint64 m_shownTrack = 0; ///< the track whose crops and plots are shown
    double m_trackFps = 0;   ///< of the selected track's video (its sample rate)
    qint64 m_trackVideo = 0; ///< the selected track's video
    quint64 m_loadId = 0;
    bool m_loading = false;
};

} // namespace hp::ui
