// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/neighbours/embedjob.h"
#include "widgets/neighbours/neighbourset.h"

#include <QWidget>

#include <memory>
#include <vector>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QPushButton;
class QSpinBox;

namespace hp::ui {

struct JobOutcome;
class ProjectSession;
class StripCrops;

/// The nearest-neighbour panel (reference.md §8): pick a crop (typed as "track/sample", or
/// sent by the tracks view's filmstrip or the states queue through showNeighbours) and see its
/// top-k neighbours under an embedding set from `handprobe embed` (the project's
/// `<project>.data/embeddings/*.npy`, `.npy` files one folder below the project with an embed
/// index beside them, or any file opened), with their cosine scores, as a grid of crops.
/// Options: k, the one-per-video rule (the best crop of each other video), and hand -> object
/// for TSC+OHC (the query is the crop's row in a second, hand-network embedding file; the
/// results are object crops). Double-clicking a neighbour asks to show its video frame
/// (browseRequested). Searches are exact and run on the GUI thread (one pass over the rows:
/// milliseconds for tens of thousands); crops come from the strips. "Embed with checkpoint…"
/// embeds the project's crops in-process (embedWithCheckpoint) and then searches the new
/// file. GUI thread only.
class NeighboursView : public QWidget {
    Q_OBJECT
public:
    explicit NeighboursView(ProjectSession& session, QWidget* parent = nullptr);
    ~NeighboursView() override;

    /// Loads the object embeddings searched (replacing the current ones). False with `error`
    /// set when the file cannot be read.
    bool openEmbeddings(const QString& npyPath, QString* error = nullptr);
    /// Loads hand-network embeddings to query with (hand -> object); an empty path: query
    /// with the object embeddings themselves.
    bool openQueryEmbeddings(const QString& npyPath, QString* error = nullptr);
    /// Uses the sets directly (tests); `query` may be null (object -> object).
    void setEmbeddings(std::shared_ptr<const NeighbourSet> database,
                       std::shared_ptr<const NeighbourSet> query = nullptr);

    /// Searches the neighbours of `crop` with the current options. False (with the reason in
    /// the status line) when the query set has no such crop.
    bool showNeighbours(const CropKey& crop);
    /// Same with the query set's row of id `id` (an `embed --images` file name: the states
    /// queue's crops).
    bool showNeighboursOfId(const QString& id);
    /// Same with a row of the query set.
    bool showNeighboursOfRow(qint64 row);

    /// Embeds the project's strip crops with `request` as a compute job of the session's
    /// JobRunner (progress and Cancel in the Jobs dock; the button cancels too). When it
    /// succeeds the file is listed and opened: as the searched set, or for the hand network as
    /// the query set. Returns the job id, 0 without a project or while one runs (status line).
    int embedWithCheckpoint(EmbedJobRequest request);
    /// The running embed job, 0 when none.
    int embedJob() const noexcept { return m_embedJob; }

    void setK(int k);
    void setOnePerVideo(bool enabled);

    /// The listed neighbours, best first (rows of the searched set).
    const std::vector<core::NeighbourHit>& hits() const noexcept { return m_hits; }
    QListWidget* grid() const noexcept { return m_grid; }
    QLabel* status() const noexcept { return m_status; }

Q_SIGNALS:
    /// Show frame `frame` (0-based) of video `videoId`, track `trackId` selected.
    void browseRequested(qint64 videoId, qint64 frame, qint64 trackId);

private:
    void onProjectOpened();
    void refreshFileChoices();
    void rerun();
    void activate(int index);
    void chooseEmbedding();
    void onEmbedFinished(const JobOutcome& outcome);
    QImage thumbnail(const NeighbourSet& set, qint64 row, bool hand);

    ProjectSession& m_session;
    std::unique_ptr<StripCrops> m_crops;
    std::shared_ptr<const NeighbourSet> m_database;
    std::shared_ptr<const NeighbourSet> m_query; ///< null: the database itself
    std::vector<core::NeighbourHit> m_hits;
    qint64 m_queryRow = -1;
    QComboBox* m_file;
    QComboBox* m_queryFile;
    QLineEdit* m_crop;
    QSpinBox* m_k;
    QCheckBox* m_onePerVideo;
    QLabel* m_queryImage;
    QListWidget* m_grid;
    QLabel* m_status;
    QPushButton* m_embed;
    int m_embedJob = 0;
    EmbedJobRequest m_embedRequest; ///< of m_embedJob
};

} // namespace hp::ui
