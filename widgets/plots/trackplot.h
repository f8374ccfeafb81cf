// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QVector>
#include <QWidget>

#include <array>

class QCustomPlot;
class QCPItemStraightLine;
class QLabel;

namespace hp::ui {

struct TrackAnalysis;

/// The series the track plots show, in 456x256 detector pixels (reference §2.1) over frames.
struct TrackPlotSeries {
    QVector<double> frames;       ///< per entry
    QVector<double> rawWidth;     ///< (r - l) * 456
    QVector<double> rawHeight;    ///< (b - t) * 256
    QVector<double> medianWidth;  ///< median_filter(w, 10) (the mining's window and median)
    QVector<double> medianHeight; ///< median_filter(h, 10)
    QVector<double> squareSide;   ///< side of the smoothed, dilated square crop box
    QVector<double> handFrames;   ///< frames of the sampled entries that have a hand
    /// h^m = m(hand) relative to the same sample's raw object box (reference §2.4):
    /// (cx_o - cx_h) / W_o, (cy_o - cy_h) / H_o, W_h / W_o, H_h / H_o.
    std::array<QVector<double>, 4> motion;
};

/// The plot series of `analysis` (median filter and even-window rule from `upperMedian`, as
/// the mining used them). Pure.
TrackPlotSeries trackPlotSeries(const TrackAnalysis& analysis, bool upperMedian = true);

/// The track inspector's plots (QCustomPlot): the object box size over time (raw width and
/// height, their median-filtered values, the dilated square's side) and, below it on the same
/// frame axis, the hand motion features h^m of the samples with a hand. A vertical line marks
/// the player's frame; a click on either plot asks for that frame. GUI thread only.
class TrackPlot : public QWidget {
    Q_OBJECT
public:
    explicit TrackPlot(QWidget* parent = nullptr);

    void setSeries(const TrackPlotSeries& series);
    void clear();
    void setCurrentFrame(double frame);
    /// Graph count of the size plot and the motion plot, for tests.
    std::pair<int, int> graphCounts() const;
    /// Points in the size plot's first graph, for tests.
    int sizePointCount() const;
    /// The legends beside the size plot and the motion plot, for tests.
    std::pair<QLabel*, QLabel*> legends() const { return {m_sizeLegend, m_motionLegend}; }

Q_SIGNALS:
    void frameClicked(qint64 frame);

private:
    QCustomPlot* m_size;
    QCustomPlot* m_motion;
    QCPItemStraightLine* m_sizeCursor;
    QCPItemStraightLine* m_motionCursor;
    QLabel* m_sizeLegend;
    QLabel* m_motionLegend;
};

} // namespace hp::ui
