// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <functional>
#include <memory>

class QThreadPool;

namespace hp::ui {

/// Background work that must run one task at a time, in order, apart from the shared loads
/// (the heatmap cache lookups, the heatmap view's request writer): a thread of its own at
/// kLoaderNice (loaderpool.h), so it never holds up a loaderPool() load or the GUI thread.
/// GUI thread only; the destructor waits for the queued tasks.
class SerialLoader {
public:
    SerialLoader();
    ~SerialLoader();
    SerialLoader(const SerialLoader&) = delete;
    SerialLoader& operator=(const SerialLoader&) = delete;

    /// Queues `task`; it runs after every task queued before it. What it throws is dropped.
    void start(std::function<void()> task);
    /// Blocks until every queued task has run (tests, shutdown).
    void waitForDone();

private:
    std::unique_ptr<QThreadPool> m_pool;
};

} // namespace hp::ui
