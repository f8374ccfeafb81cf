// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/neighbours/neighbourset.h"

#include <QImage>
#include <QList>
#include <QPair>

#include <optional>

namespace hp::db {
class Project;
}

namespace hp::ui {

/// Where a crop lives in its video, for click-through (BrowserView::openVideo).
struct CropLocation {
    qint64 videoId = 0;
    qint64 frame = 0; ///< 0-based
    qint64 trackId = 0;
};

/// Pixels and places of strip crops: crop k of a segment is the k-th square of its object (or
/// hand) strip image in the project's data folder; its frame is sample range.first + k of the
/// stored track. The last few strips stay decoded (a neighbour list often hits one track
/// several times). GUI thread only; the project must outlive it.
class StripCrops {
public:
    explicit StripCrops(db::Project& project);

    /// The crop's image, or a null image when the segment, its strip or the sample is missing.
    QImage crop(const CropKey& key, bool hand = false);
    /// The crop's video (code `video`), frame and track, or nullopt when the project has no
    /// such video, segment or sample.
    std::optional<CropLocation> locate(const CropKey& key, const QString& video);

private:
    QImage strip(const QString& path);

    db::Project& m_project;
    QList<QPair<QString, QImage>> m_recent; ///< most recent first
};

} // namespace hp::ui
