// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/states/cropimagesource.h"

#include "db/project.h"
#include "db/videorepository.h"

#include <QFile>

#include <cstdio>

namespace hp::ui {

CropImageSource::CropImageSource(db::Project& project)
    : m_project(project)
{
}

QImage CropImageSource::crop(const db::StateCropRecord& crop)
{
    const std::filesystem::path file = m_project.dataDir() / "crops" / crop.file;
    QImage image(QString::fromStdString(file.string()));
    if (!image.isNull() || !crop.box || !crop.frameNumber)
        return image;
    return cutCrop(frame(crop.videoCode, *crop.frameNumber), crop);
}

QImage CropImageSource::cutCrop(const QImage& frame, const db::StateCropRecord& crop)
{
    if (frame.isNull() || !crop.box)
        return {};
    const auto& b = *crop.box;
    // [l, t, r, b) as PIL's crop reads the EPIC-STATES boxes: r - l columns.
    return frame.copy(QRect(int(b[0]), int(b[1]), int(b[2] - b[0]), int(b[3] - b[1])));
}

const CropImageSource::VideoSource& CropImageSource::source(const std::string& videoCode)
{
    auto it = m_sources.find(videoCode);
    if (it == m_sources.end()) {
        VideoSource s;
        if (const auto video = db::VideoRepository(m_project.connection()).findByCode(videoCode)) {
            const std::filesystem::path path = m_project.resolvePath(video->path);
            std::error_code ec;
            if (video->sourceKind == "frames")
                s.folder = path;
            else if (std::filesystem::is_regular_file(path, ec))
                s.file = path;
        }
        it = m_sources.emplace(videoCode, std::move(s)).first;
    }
    return it->second;
}

std::filesystem::path CropImageSource::videoFile(const std::string& videoCode)
{
    return source(videoCode).file;
}

QImage CropImageSource::frame(const std::string& videoCode, std::int64_t frameNumber)
{
    const std::filesystem::path& folder = source(videoCode).folder;
    if (folder.empty() || frameNumber < 1)
        return {};
    char name[32];
    for (const char* ext : {"jpg", "png"}) {
        std::snprintf(name, sizeof name, "frame_%010lld.%s", static_cast<long long>(frameNumber),
                      ext);
        const QString path = QString::fromStdString((folder / name).string());
        if (QFile::exists(path))
            return QImage(path);
    }
    return {};
}

} // namespace hp::ui
