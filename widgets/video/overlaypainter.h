// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/detections.h"

#include <QColor>
#include <QRectF>
#include <QString>

#include <vector>

class QPainter;

namespace hp::ui {

class VideoAnnotations;

/// Which overlay layers are drawn, and from which score on. Toggled from the overlay legend.
struct OverlayOptions {
    bool hands = true;    ///< hand boxes, coloured by side, with contact state and score
    bool objects = true;  ///< object boxes with score
    bool links = true;    ///< hand → object links (hands in contact with an object)
    bool trackIds = true; ///< the mined track id on each tracked object box
    /// Hands and objects with a score below this are not drawn (and not linked).
    double minScore = 0.2;

    friend bool operator==(const OverlayOptions&, const OverlayOptions&) = default;
};

/// What is drawn over one frame: its detections and, per object, the mined track it belongs
/// to. Built by overlayFor(); plain data, cheap to build per displayed frame.
struct FrameOverlay {
    core::FrameDetections detections;
    std::vector<int> objectTrack; ///< per object: the track number, -1 when untracked
    int highlightedTrack = -1;    ///< track number drawn emphasised, -1 for none
};

/// The overlay of frame `frame` of `annotations` (empty when it has no detections), with the
/// track numbered `highlightedTrack` emphasised.
FrameOverlay overlayFor(const VideoAnnotations& annotations, int frame, int highlightedTrack);

/// Short contact-state names: "no contact", "self", "other person", "portable", "stationary".
QString contactLabel(core::HandState state);
/// Colour of a contact state (timeline lanes, label chips).
QColor contactColor(core::HandState state);
/// Colour of a hand side: left blue, right orange.
QColor sideColor(core::HandSide side);
QColor objectColor();
QColor trackColor();

/// Paints `overlay` onto `painter` for a video frame drawn into `imageRect` (device
/// coordinates of the painter; detections are normalised to it). Hands and objects below
/// options.minScore are skipped; a hand in contact with a portable or stationary object gets a
/// link from its box centre along its offset to the object it is matched to (the HOA matcher,
/// core::matchHandsToObjects, over the drawn boxes). Labels are kept inside `clip` (the visible
/// area) where possible. GUI thread, or any thread painting on a QImage.
void paintOverlay(QPainter& painter, const QRectF& imageRect, const QRectF& clip,
                  const FrameOverlay& overlay, const OverlayOptions& options);

} // namespace hp::ui
