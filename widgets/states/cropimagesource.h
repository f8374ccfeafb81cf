// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "db/labelrepository.h"

#include <QImage>
#include <QString>

#include <filesystem>
#include <map>
#include <string>

namespace hp::db {
class Project;
}

namespace hp::ui {

/// Where the labelling view finds pixels for a crop (docs/annotation.md "Images"): the crop
/// image `<project>.data/crops/<file>` (as the released EPIC-STATES crops are named), and the
/// full frame and its neighbours from the crop's video when that video is an EPIC frame
/// folder (`frame_%010d.jpg`, read directly, no decoder on the GUI thread). A crop without
/// an image file is cut from its frame by the crop box. Frames of a video file are decoded
/// off the GUI thread by VideoContextLoader: videoFile() says where. Anything missing gives a
/// null QImage; the caller draws a placeholder. GUI thread only; the project must outlive the
/// source.
class CropImageSource {
public:
    explicit CropImageSource(db::Project& project);

    /// The crop's pixels, or a null image.
    QImage crop(const db::StateCropRecord& crop);
    /// Frame `frameNumber` of video `videoCode` (EPIC numbering, from 1), or a null image.
    QImage frame(const std::string& videoCode, std::int64_t frameNumber);
    /// The video file of `videoCode` when it is a file (not a frame folder) that exists, else
    /// an empty path.
    std::filesystem::path videoFile(const std::string& videoCode);
    /// `crop`'s box cut from `frame` (null when either is missing).
    static QImage cutCrop(const QImage& frame, const db::StateCropRecord& crop);

private:
    /// Where the pixels of a video are: one of the two paths is set, or neither.
    struct VideoSource {
        std::filesystem::path folder; ///< an EPIC frame folder
        std::filesystem::path file;   ///< a video file
    };
    const VideoSource& source(const std::string& videoCode);

    db::Project& m_project;
    std::map<std::string, VideoSource> m_sources; ///< by video code
};

} // namespace hp::ui
