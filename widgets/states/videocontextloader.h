// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/video/frameprovider.h"

#include <QImage>
#include <QObject>
#include <QString>

#include <cstdint>
#include <deque>
#include <memory>

namespace hp::ui {

/// The labelling view's frames from a video file (docs/annotation.md "Images"): the crop's
/// frame and its context frames, decoded one after the other on a FrameProvider thread so the
/// GUI thread never decodes. A new load() replaces the previous one: frames of an older crop
/// that arrive late are dropped, and a video stays open while consecutive crops come from it.
/// GUI thread only.
class VideoContextLoader : public QObject {
    Q_OBJECT
public:
    explicit VideoContextLoader(QObject* parent = nullptr);
    ~VideoContextLoader() override;

    /// Starts decoding `frameNumbers` (EPIC numbering, from 1; the first is shown first) of
    /// `videoFile`, with `indexCacheDir` the project's video-index cache folder. Each frame
    /// answers frameLoaded(), or nothing when it does not exist or fails to decode.
    void load(const QString& videoFile, const QString& indexCacheDir,
              const std::vector<std::int64_t>& frameNumbers);
    /// Drops what is pending (nothing more is emitted for the current load).
    void clear();

Q_SIGNALS:
    void frameLoaded(std::int64_t frameNumber, const QImage& image);
    /// The video could not be opened: one line naming the file and the problem.
    void failed(const QString& message);

private:
    void requestNext();

    std::unique_ptr<FrameProviderThread> m_thread;
    QString m_openFile;
    quint64 m_openId = 0;
    bool m_isOpen = false;
    quint64 m_requestId = 0;
    std::deque<std::int64_t> m_pending;
};

} // namespace hp::ui
