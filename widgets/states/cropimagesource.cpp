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
    const QImage full = frame(crop.videoCode, *crop.frameNumber);
    if (full.isNull())
        return {};
    const auto& b = *crop.box;
    return full.copy(QRect(QPoint(int(b[0]), int(b[1])), QPoint(int(b[2]), int(b[3]))));
}

QImage CropImageSource::frame(const std::string& videoCode, std::int64_t frameNumber)
{
    auto it = m_folders.find(videoCode);
    if (it == m_folders.end()) {
        std::filesystem::path folder;
        if (const auto video = db::VideoRepository(m_project.connection()).findByCode(videoCode);
            video && video->sourceKind == "frames")
            folder = m_project.resolvePath(video->path);
        it = m_folders.emplace(videoCode, folder).first;
    }
    if (it->second.empty() || frameNumber < 1)
        return {};
    char name[32];
    for (const char* ext : {"jpg", "png"}) {
        std::snprintf(name, sizeof name, "frame_%010lld.%s", static_cast<long long>(frameNumber),
                      ext);
        const QString path = QString::fromStdString((it->second / name).string());
        if (QFile::exists(path))
            return QImage(path);
    }
    return {};
}

} // namespace hp::ui
