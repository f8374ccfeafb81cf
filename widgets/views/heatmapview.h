// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/heatmaps/heatmapimage.h"
#include "widgets/heatmaps/requestsaver.h"

#include <QImage>
#include <QWidget>

#include <opencv2/core/mat.hpp>

#include <array>
#include <string>
#include <vector>

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;

namespace hp::ui {

class GraspSelector;
class HeatmapCanvas;
class HeatmapComputer;
struct HeatmapDelivery;
struct JobOutcome;
class ProjectSession;

/// Heatmaps over a frame: ROI, per-grasp and affordance maps computed in-process from an ACP
/// checkpoint (ml::HeatmapPredictor as compute jobs of the session's JobRunner, cached under
/// `<project>.data/heatmaps/`; the coarse preview appears first and each refined pass replaces
/// it in place; a cache hit shows at once), or loaded from files (`handprobe infer` .npy,
/// H x W or H x W x 33, 8-bit PNG). Colour map, opacity and threshold sliders, the grasp
/// selector, and a swipe or side-by-side comparison of A with B: a second checkpoint, the
/// project's EPIC-ROI annotation of the frame, or a file. Hovering shows the value. The last
/// computed request (checkpoints, settings and the source picture) is kept in the cache
/// folder (written off the GUI thread, and only when it changed) and computed again (normally
/// a cache hit) when the project is next shown here.
/// While a computation runs the dynamic property `hpLoading` is true. GUI thread only.
class HeatmapView : public QWidget {
    Q_OBJECT
public:
    /// What the B side shows.
    enum class Second { None, Checkpoint, EpicRoiTruth };

    explicit HeatmapView(ProjectSession& session, QWidget* parent = nullptr);
    ~HeatmapView() override;

    /// Uses `image` as the source picture (an image file); clears the maps.
    bool openImage(const QString& path, QString* error = nullptr);
    /// Uses frame `frameNumber` (0-based) of video `videoCode` (its decoded picture `frame`) as
    /// the source; clears the maps. The browser's "Heatmap of this frame".
    void setSourceFrame(const QImage& frame, const QString& videoCode, qint64 frameNumber);
    /// Loads map `layer` (0: A, 1: B) from a .npy (H x W, or H x W x C channels) or an 8-bit
    /// PNG (values / 255, e.g. EPIC-ROI ground truth).
    bool openMap(int layer, const QString& path, QString* error = nullptr);
    /// Sets map `layer` to `channels` planes of the same size (1 for ROI, 33 for grasps).
    void setMap(int layer, std::vector<HeatmapImage> channels, const QString& caption);

    /// Selects (adding when new) the ACP checkpoint of `layer`; for layer 1 also sets
    /// second() to Checkpoint.
    void setCheckpoint(int layer, const QString& path);
    QString checkpoint(int layer) const;
    void setSecond(Second second);
    Second second() const;
    /// Kind box index = ml::HeatmapKind; scales "30,50,80" and grid "80x50" (§5.7 defaults,
    /// §5.8's 80 / 40x40 for grasp and affordance).
    QComboBox* kindBox() const noexcept { return m_kind; }
    QLineEdit* scalesEdit() const noexcept { return m_scales; }
    QLineEdit* gridEdit() const noexcept { return m_gridEdit; }

    /// Computes A from its checkpoint, and B (from the second checkpoint or the EPIC-ROI
    /// annotation) as chosen. A project frame gets §5.7's hand filter, as `handprobe infer
    /// --hand-mask` does: squares whose context touches a hand are skipped, the hands being
    /// those of the frame's EPIC-ROI annotation (value 128, the reference's `hand_cond`) or,
    /// without one, its hand detections (score > 0.1) as boxes; a loose image has none. False
    /// with the reason in status() when it cannot start (no picture, no checkpoint, bad scales
    /// or grid, unreadable detections).
    bool compute();
    /// Cancels both layers' jobs.
    void cancel();

    HeatmapCanvas* canvas() const noexcept { return m_canvas; }
    GraspSelector* graspSelector() const noexcept { return m_grasp; }
    HeatmapComputer* computer() const noexcept { return m_computer; }
    /// A only / swipe / side by side (index = HeatmapCanvas::Compare).
    QComboBox* compareBox() const noexcept { return m_compare; }
    /// Colour scale: index = Stretch (0 to 1, stretched to min..max or 2nd..98th percentile).
    QComboBox* rangeBox() const noexcept { return m_range; }
    QString status() const;
    /// Writes the last request for the next session (tests: waitForDone(), written()).
    RequestSaver& requestSaver() noexcept { return m_saver; }

Q_SIGNALS:
    /// A computed pass of `layer` is on the canvas (coarse ones first, `final` last).
    void mapShown(int layer, int pass, bool final, bool fromCache);

protected:
    void showEvent(QShowEvent* event) override;

private:
    struct Source {
        QImage frame;
        QString frameId; ///< cache id
        QString caption;
        QString videoCode;
        qint64 frameNumber = -1;
    };
    void setSource(Source source);
    void showChannel();
    void applyStyle();
    void setStatus(const QString& text);
    void reloadCheckpoints();
    void onUpdated(int layer, const HeatmapDelivery& delivery);
    void onFinished(int layer, const JobOutcome& outcome);
    bool showEpicRoiTruth();
    /// The EPIC-ROI name of the source frame ("P01_01_frame_0000000008").
    std::string epicName() const;
    /// §5.7's hand filter of a project frame (see compute()); empty for a loose image.
    cv::Mat handMask() const;
    /// The request as view.json stores it.
    std::string requestText() const;
    void saveRequest();
    void restoreRequest();
    void refreshBusy();

    ProjectSession& m_session;
    HeatmapCanvas* m_canvas;
    GraspSelector* m_grasp;
    std::array<QComboBox*, 2> m_checkpoints;
    QComboBox* m_kind;
    QLineEdit* m_scales;
    QLineEdit* m_gridEdit;
    QPushButton* m_computeButton;
    QComboBox* m_colormap;
    QComboBox* m_range;
    QComboBox* m_compare;
    QSlider* m_opacity;
    QSlider* m_threshold;
    QLabel* m_status;
    QLabel* m_value;
    HeatmapComputer* m_computer;
    Source m_source;
    std::array<std::vector<HeatmapImage>, 2> m_maps;
    std::array<QString, 2> m_captions;
    bool m_restorePending = false;
    std::string m_savedRequest; ///< requestText() last saved or restored
    RequestSaver m_saver;
};

} // namespace hp::ui
