// SPDX-License-Identifier: GPL-3.0-or-later
// Child process for tst_crashsafety: writes to a project as fast as it can through the real
// repositories, printing "ack <n>" after each committed edit, until it is killed.
// Usage: hp_crashwriter PROJECT MODE   (MODE: jobs | videos)
#include "db/jobrepository.h"
#include "db/project.h"
#include "db/videorepository.h"

#include <cstdio>
#include <string>

int main(int argc, char** argv)
{
    if (argc != 3)
        return 2;
    hp::db::Project project = hp::db::Project::open(argv[1]);
    const std::string mode = argv[2];
    hp::db::JobRepository jobs(project.connection());
    hp::db::VideoRepository videos(project.connection());
    const std::int64_t job = mode == "jobs" ? jobs.create("crash-test", "writer", "{}") : 0;
    for (long n = 1;; ++n) {
        if (mode == "jobs") {
            // A job's life: progress updates and metric points, each its own transaction.
            jobs.updateProgress(job, "step " + std::to_string(n), 0.5, 10.0, "steps", 1.0);
            jobs.addMetric(job, "loss", n, double(n) / 100, 1.0 / double(n));
        } else {
            // An import-like edit: a multi-row transaction that must appear whole or not at all.
            hp::db::writeTransaction(project.connection(), [&] {
                videos.add({0, "P" + std::to_string(n % 50) + "_" + std::to_string(n),
                            "P" + std::to_string(n % 50), "v.mp4", "file", 50, n, 456, 256});
                project.connection().exec("UPDATE meta SET value = '" + std::to_string(n) +
                                          "' WHERE key = 'name'");
            });
        }
        std::printf("ack %ld\n", n);
        std::fflush(stdout);
    }
}
