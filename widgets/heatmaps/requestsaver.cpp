// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/heatmaps/requestsaver.h"

#include "core/base/files.h"

#include <QBuffer>

#include <mutex>
#include <optional>

namespace fs = std::filesystem;

namespace hp::ui {

struct RequestSaver::Shared {
    struct Request {
        fs::path dir;
        std::string name;
        std::string text;
        std::string frameName;
        QImage frame;
    };
    std::mutex mutex;
    std::optional<Request> pending;
    bool writing = false; ///< a writer task is queued or running
    int written = 0;

    /// Writer thread: writes queued requests until none is left.
    void drain()
    {
        for (;;) {
            Request r;
            {
                std::lock_guard lock(mutex);
                if (!pending) {
                    writing = false;
                    return;
                }
                r = std::move(*pending);
                pending.reset();
            }
            try {
                fs::create_directories(r.dir);
                QByteArray png;
                QBuffer buffer(&png);
                buffer.open(QIODevice::WriteOnly);
                r.frame.save(&buffer, "PNG");
                core::writeFileAtomic(r.dir / r.frameName,
                                      std::string_view(png.constData(), std::size_t(png.size())));
                core::writeFileAtomic(r.dir / r.name, r.text);
            } catch (const std::exception&) {
                // Only a convenience for the next session; the maps themselves are cached.
            }
            std::lock_guard lock(mutex);
            ++written;
        }
    }
};

RequestSaver::RequestSaver()
    : m_shared(std::make_shared<Shared>())
{
}

RequestSaver::~RequestSaver() = default; // m_writer waits for the write in progress

void RequestSaver::save(const fs::path& dir, std::string name, std::string text,
                        std::string frameName, const QImage& frame)
{
    std::lock_guard lock(m_shared->mutex);
    m_shared->pending =
        Shared::Request{dir, std::move(name), std::move(text), std::move(frameName), frame};
    if (m_shared->writing)
        return;
    m_shared->writing = true;
    m_writer.start([shared = m_shared] { shared->drain(); });
}

void RequestSaver::waitForDone()
{
    m_writer.waitForDone();
}

int RequestSaver::written() const
{
    std::lock_guard lock(m_shared->mutex);
    return m_shared->written;
}

} // namespace hp::ui
