// SPDX-License-Identifier: GPL-3.0-or-later
// Per-thread scheduling priority: background work (GUI loaders, compute jobs, training data
// loaders) runs nicer than the thread that must stay responsive or keep the cores.
#pragma once

namespace hp::core {

/// The calling thread's nice value (Linux: each thread has its own; QThread's priorities do
/// nothing for normal threads there). 0 where it cannot be read or on other systems.
int threadNice() noexcept;

/// Lowers the calling thread's priority to nice value `niceness` (clamped to 19); a thread at
/// that value or lower in priority already is left alone, so it is never raised (a program
/// started at nice 10 keeps its background threads at 10 or nicer). Threads it creates from
/// then on inherit the value. Cheap and idempotent; a refusal (a sandbox) leaves the thread
/// as it was. No-op on other systems.
void setThreadNice(int niceness) noexcept;

} // namespace hp::core
