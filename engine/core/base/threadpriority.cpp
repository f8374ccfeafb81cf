// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/threadpriority.h"

#include <algorithm>
#include <cerrno>

#ifdef __linux__
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace hp::core {

int threadNice() noexcept
{
#ifdef __linux__
    // PRIO_PROCESS with a thread id is that thread only; errno tells -1 from a failure.
    errno = 0;
    const int nice = ::getpriority(PRIO_PROCESS, id_t(::gettid()));
    return errno == 0 ? nice : 0;
#else
    return 0;
#endif
}

void setThreadNice(int niceness) noexcept
{
#ifdef __linux__
    niceness = std::min(niceness, 19);
    if (threadNice() >= niceness)
        return;
    ::setpriority(PRIO_PROCESS, id_t(::gettid()), niceness);
#else
    (void)niceness;
#endif
}

} // namespace hp::core
