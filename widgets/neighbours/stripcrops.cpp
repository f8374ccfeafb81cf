// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/neighbours/stripcrops.h"

#include "db/project.h"
#include "db/trackrepository.h"
#include "db/videorepository.h"

namespace hp::ui {
namespace {

constexpr int kKeptStrips = 8;

} // namespace

StripCrops::StripCrops(db::Project& project)
    : m_project(project)
{
}

QImage StripCrops::strip(const QString& path)
{
    for (qsizetype i = 0; i < m_recent.size(); ++i)
        if (m_recent[i].first == path) {
            m_recent.move(i, 0);
            return m_recent.front().second;
        }
    QImage image(path);
    m_recent.prepend({path, image});
    if (m_recent.size() > kKeptStrips)
        m_recent.removeLast();
    return image;
}

QImage StripCrops::crop(const CropKey& key, bool hand)
{
    const auto segment =
        db::TrackRepository(m_project.connection()).segment(key.track.toStdString());
    if (!segment)
        return {};
    const std::string& relative = hand ? segment->handStrip : segment->objectStrip;
    if (relative.empty())
        return {};
    const QImage image = strip(QString::fromStdString((m_project.dataDir() / relative).string()));
    const int side = image.height();
    if (image.isNull() || key.sample < 0 || qint64(key.sample + 1) * side > image.width())
        return {};
    return image.copy(key.sample * side, 0, side, side);
}

std::optional<CropLocation> StripCrops::locate(const CropKey& key, const QString& video)
{
    db::TrackRepository tracks(m_project.connection());
    const auto segment = tracks.segment(key.track.toStdString());
    const auto record = db::VideoRepository(m_project.connection()).findByCode(video.toStdString());
    if (!segment || !record || key.sample < 0 || key.sample >= segment->range.count)
        return std::nullopt;
    std::optional<CropLocation> found;
    tracks.forEachObjectTrack(record->id, [&](const db::ObjectTrackRecord& t) {
        const std::size_t k = std::size_t(segment->range.first + key.sample);
        if (t.id == segment->trackId && k < t.track.samples.size())
            found = CropLocation{record->id, t.track.samples[k].frame, t.id};
    });
    return found;
}

} // namespace hp::ui
