// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/annotationloader.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/text.h"
#include "core/io/hoa.h"
#include "db/connection.h"
#include "db/detectionrepository.h"
#include "db/narrationrepository.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"
#include "widgets/video/videoannotations.h"

#include <QCoreApplication>

namespace hp::ui {
namespace {

void loadDetections(db::Connection& connection, const db::VideoRecord& video, VideoAnnotations& out,
                    core::Feedback& feedback)
{
    const std::vector<db::DetectionFrameRow> rows =
        db::DetectionRepository(connection).rawFrames(video.id);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        if (i % 4096 == 0) {
            feedback.throwIfCanceled();
            feedback.setProgress(double(i), double(rows.size()), "frames");
        }
        const db::DetectionFrameRow& row = rows[i];
        core::FrameDetections frame;
        try {
            frame = core::decodeDetections(std::as_bytes(std::span(row.data)));
        } catch (const core::Error& e) {
            throw core::Error(core::str(connection.path().string(), ": detections of ", video.code,
                                        " frame index ", row.frameIndex, ": ", e.what()));
        }
        out.detections.add(row.frameIndex, frame);
    }
}

void loadTracks(db::Connection& connection, const std::filesystem::path& dataDir,
                std::int64_t videoId, VideoAnnotations& out, core::Feedback& feedback)
{
    const auto resolve = [&](const std::string& stored) {
        return stored.empty() ? QString() : QString::fromStdString((dataDir / stored).string());
    };
    db::TrackRepository(connection)
        .forEachObjectTrack(videoId, [&](const db::ObjectTrackRecord& r) {
            feedback.throwIfCanceled();
            const core::ObjectTrack& raw = r.track.track;
            if (raw.entries.empty())
                return;
            TrackSpan t;
            t.trackId = r.id;
            t.trackIndex = raw.index;
            t.startFrame = raw.entries.front().frame;
            t.endFrame = raw.entries.back().frame;
            t.entries = raw.entries;
            t.samples = r.track.samples;
            for (const db::TrackSegmentRecord& s : r.segments)
                t.strips.push_back(
                    {resolve(s.objectStrip), resolve(s.handStrip), s.range.first, s.range.count});
            out.tracks.push_back(std::move(t));
        });
}

void loadNarrations(db::Connection& connection, std::int64_t videoId, VideoAnnotations& out)
{
    for (const db::NarrationRecord& n : db::NarrationRepository(connection).forVideo(videoId))
        out.narrations.push_back({int(n.startFrame - 1), int(n.stopFrame - 1),
                                  QString::fromStdString(n.verb), QString::fromStdString(n.noun),
                                  QString::fromStdString(n.narration)});
}

/// Labelled state crops and ROI frames of the video (EPIC frame numbers are 1-based).
void loadMarks(db::Connection& connection, const std::string& videoCode, VideoAnnotations& out)
{
    db::Statement labels = connection.prepare(
        "SELECT c.frame_number, c.category, group_concat(l.states, ' | ') FROM state_crops c "
        "JOIN state_labels l ON l.crop_id = c.id "
        "WHERE c.video_code = ? AND c.frame_number IS NOT NULL GROUP BY c.id");
    labels.bind(1, videoCode);
    while (labels.step())
        out.marks.push_back(
            {int(labels.columnInt(0) - 1), FrameMark::Kind::StateLabel,
             QStringLiteral("%1: %2").arg(QString::fromStdString(labels.columnText(1)),
                                          QString::fromStdString(labels.columnText(2)))});
    db::Statement roi = connection.prepare(
        "SELECT f.frame_number, f.name, (SELECT count(*) FROM roi_regions r WHERE r.frame_id = "
        "f.id), (SELECT count(*) FROM roi_rasters r WHERE r.frame_id = f.id) FROM roi_frames f "
        "WHERE f.video_code = ?");
    roi.bind(1, videoCode);
    while (roi.step())
        out.marks.push_back(
            {int(roi.columnInt(0) - 1), FrameMark::Kind::Roi,
             QCoreApplication::translate("hp::ui::AnnotationLoader", "ROI %1: %2 regions, %3 masks")
                 .arg(QString::fromStdString(roi.columnText(1)))
                 .arg(roi.columnInt(2))
                 .arg(roi.columnInt(3))});
}

} // namespace

std::shared_ptr<VideoAnnotations>
loadVideoAnnotations(db::Connection& connection, const std::filesystem::path& dataDir,
                     std::int64_t videoId, std::int64_t frameCount, core::Feedback& feedback)
{
    auto out = std::make_shared<VideoAnnotations>();
    const std::optional<db::VideoRecord> video = db::VideoRepository(connection).findById(videoId);
    if (!video)
        throw core::Error(core::str(connection.path().string(), ": no video with id ", videoId));
    feedback.setStage("detections");
    loadDetections(connection, *video, *out, feedback);
    out->detections.resize(frameCount);
    feedback.setStage("tracks");
    loadTracks(connection, dataDir, videoId, *out, feedback);
    feedback.setStage("narrations");
    loadNarrations(connection, videoId, *out);
    loadMarks(connection, video->code, *out);
    out->finish();
    return out;
}

AnnotationLoader projectAnnotationLoader(const std::filesystem::path& projectFile,
                                         const std::filesystem::path& dataDir, std::int64_t videoId,
                                         std::int64_t frameCount)
{
    return [projectFile, dataDir, videoId, frameCount](core::Feedback& feedback) {
        db::Connection connection =
            db::Connection::open(projectFile, db::Connection::Mode::ReadOnly);
        return loadVideoAnnotations(connection, dataDir, videoId, frameCount, feedback);
    };
}

} // namespace hp::ui
