// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/base/threadpriority.h"

#include <QtConcurrent>

#include <exception>
#include <type_traits>
#include <utility>

class QThreadPool;

namespace hp::ui {

/// The nice value of a loader thread (Linux: a thread's own; the GUI thread stays at 0). A
/// runnable GUI thread then gets a core before the loads: opening the 50k-track bench project
/// (bench_gui, load 10) with the loads at nice 0 stalled the event loop 132-156 ms, nearly all
/// of it waiting for a core behind them; at 5, 33-73 ms with the table in 0.77-0.89 s; at 10,
/// 29-63 ms, but the table load (50 ms of CPU) took 1.4-2.2 s. Not 19 (the scrub proxy
/// builder's, whose wait nobody sees).
inline constexpr int kLoaderNice = 5;

/// The thread pool of the browser's background loads (a video's annotations, the track
/// table, crop strips): run them with runLoader(), never on QThreadPool::globalInstance().
/// Qt 6.4's raster engine paints large areas in parallel on the global pool and the GUI
/// thread waits for those pieces, so a second-long load occupying the global pool's threads
/// (two on a 2-core machine) stalls the GUI thread in mid-paint. The pool lives until the
/// program ends; thread-safe.
QThreadPool* loaderPool();

/// Runs `task` (callable without arguments) on loaderPool() at kLoaderNice; the future holds
/// its result, or what it threw (read it with loaderResult()). Thread-safe. Includers link
/// Qt6::Concurrent.
template <typename Task>
auto runLoader(Task task) -> QFuture<std::invoke_result_t<Task&>>
{
    return QtConcurrent::run(loaderPool(), [task = std::move(task)]() mutable {
        core::setThreadNice(kLoaderNice); // the pool's threads only ever run loads
        return task();
    });
}

/// The result of a finished runLoader() future; rethrows what the task threw as itself (a
/// QFuture's result() gives a QUnhandledException whose what() is just "std::exception").
template <typename T>
T loaderResult(const QFuture<T>& future)
{
    try {
        return future.result();
    } catch (const QUnhandledException& e) {
        if (e.exception())
            std::rethrow_exception(e.exception());
        throw;
    }
}

} // namespace hp::ui
