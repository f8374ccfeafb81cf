// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/loaderpool.h"

#include <QThreadPool>

#include <cerrno>

#include <sys/resource.h>
#include <unistd.h>

namespace hp::ui {

QThreadPool* loaderPool()
{
    static QThreadPool pool;
    return &pool;
}

void setThreadNice(int niceness) noexcept
{
    // PRIO_PROCESS with a thread id is that thread only. Never raised: a program started at
    // nice 10 keeps its loads at 10 or lower in priority (errno tells -1 from a failure).
    const id_t thread = id_t(::gettid());
    errno = 0;
    const int now = ::getpriority(PRIO_PROCESS, thread);
    if (errno == 0 && now >= niceness)
        return;
    ::setpriority(PRIO_PROCESS, thread, niceness);
}

} // namespace hp::ui
