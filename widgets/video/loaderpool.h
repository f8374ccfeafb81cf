// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

class QThreadPool;

namespace hp::ui {

/// The thread pool of the browser's background loads (a video's annotations, the track
/// table, crop strips): run them with QtConcurrent::run(loaderPool(), ...), never on
/// QThreadPool::globalInstance(). Qt 6.4's raster engine paints large areas in parallel on the
/// global pool and the GUI thread waits for those pieces, so a second-long load occupying
/// the global pool's threads (two on a 2-core machine) stalls the GUI thread in mid-paint.
/// The pool lives until the program ends; thread-safe.
QThreadPool* loaderPool();

} // namespace hp::ui
