// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/video/videoplayer.h"

#include <cstdint>
#include <filesystem>
#include <memory>

namespace hp::db {
class Connection;
}

namespace hp::ui {

class VideoAnnotations;

/// Reads everything the browser draws for video `videoId` from an open project connection:
/// its detections (detection_frames, decoded once into VideoDetections, sized to at least
/// `frameCount`), object tracks with their entries, stored samples and strips (paths resolved
/// against `dataDir`, the project's `<name>.data/`), narrations (converted to 0-based frames)
/// and annotated frames (labelled EPIC-STATES crops, EPIC-ROI frames). No query per frame.
/// Throws core::Error naming the video and frame when stored detections do not decode (the
/// track repository's error for a bad track row); CanceledError when `feedback` is cancelled.
/// Use the connection's thread.
std::shared_ptr<VideoAnnotations>
loadVideoAnnotations(db::Connection& connection, const std::filesystem::path& dataDir,
                     std::int64_t videoId, std::int64_t frameCount, core::Feedback& feedback);

/// A loader for VideoPlayer::openVideo that opens its own read-only connection to
/// `projectFile` on the worker thread and calls loadVideoAnnotations.
AnnotationLoader projectAnnotationLoader(const std::filesystem::path& projectFile,
                                         const std::filesystem::path& dataDir, std::int64_t videoId,
                                         std::int64_t frameCount);

} // namespace hp::ui
