// SPDX-License-Identifier: GPL-3.0-or-later
// What every benchmark reports beside its figures: the CPU time it used and the machine's load.
#pragma once

#include <sys/resource.h>

#include <fstream>
#include <string>

namespace hp::bench {

/// User + system CPU seconds of the whole process (all threads).
inline double cpuSeconds()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// The one-minute load average ("?" when /proc/loadavg cannot be read).
inline std::string loadAverage()
{
    std::ifstream in("/proc/loadavg");
    std::string one;
    in >> one;
    return one.empty() ? std::string("?") : one;
}

} // namespace hp::bench
