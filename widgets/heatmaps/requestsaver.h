// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "widgets/video/serialloader.h"

#include <QImage>

#include <filesystem>
#include <memory>
#include <string>

namespace hp::ui {

/// Writes the heatmap view's last request off the GUI thread: `text` to `<dir>/<name>` and
/// the source picture PNG-encoded to `<dir>/<frameName>` (each with core::writeFileAtomic,
/// the picture first, so a request file never names a picture that is not there yet). One
/// writer thread; a request queued while another is being written replaces any older queued
/// one (latest wins), so a burst of requests costs at most two writes. Failures are ignored:
/// the request is only a convenience for the next session. GUI thread only; the destructor
/// waits for the write in progress.
class RequestSaver {
public:
    RequestSaver();
    ~RequestSaver();
    RequestSaver(const RequestSaver&) = delete;
    RequestSaver& operator=(const RequestSaver&) = delete;

    /// Queues the write; returns at once (the QImage is shared, not copied).
    void save(const std::filesystem::path& dir, std::string name, std::string text,
              std::string frameName, const QImage& frame);
    /// Blocks until every queued write is done (tests, shutdown).
    void waitForDone();
    /// Requests written so far (tests: an unchanged request is not saved again).
    int written() const;

private:
    struct Shared;
    std::shared_ptr<Shared> m_shared;
    SerialLoader m_writer;
};

} // namespace hp::ui
