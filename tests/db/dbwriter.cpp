// SPDX-License-Identifier: GPL-3.0-or-later
// Child process for the storage fault and load tests: writes to a project through the real
// repositories as fast as it can and prints "ack <n>" after each committed edit.
// Usage: hp_dbwriter PROJECT MODE TAG [SECONDS]
//   MODE jobs:    a job's progress updates and metric points (one transaction each)
//   MODE videos:  import-like transactions (a video row + a meta counter, whole or nothing)
//   MODE counter: read-modify-write increments of one shared counter (lost-update check)
// Without SECONDS it runs until killed; with it, it stops, prints "done <n>" and exits 0.
// Any error prints "error: <message>" and exits 1.
#include "db/jobrepository.h"
#include "db/project.h"
#include "db/videorepository.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace hp;

int main(int argc, char** argv)
{
    if (argc < 4)
        return 2;
    try {
        db::Project project = db::Project::open(argv[1]);
        const std::string mode = argv[2];
        const std::string tag = argv[3];
        const double seconds = argc > 4 ? std::atof(argv[4]) : 0.0;
        const auto deadline =
            std::chrono::steady_clock::now() + std::chrono::milliseconds(long(seconds * 1000));
        db::Connection& c = project.connection();
        db::JobRepository jobs(c);
        db::VideoRepository videos(c);
        const std::int64_t job = mode == "jobs" ? jobs.create("load-test", tag, "{}") : 0;
        long n = 0;
        while (seconds <= 0 || std::chrono::steady_clock::now() < deadline) {
            ++n;
            if (mode == "jobs") {
                jobs.updateProgress(job, "step " + std::to_string(n), 0.5, 10.0, "steps", 1.0);
                jobs.addMetric(job, "loss", n, double(n) / 100, 1.0 / double(n));
            } else if (mode == "videos") {
                db::writeTransaction(c, [&] {
                    videos.add(
                        {0, tag + "_" + std::to_string(n), tag, "v.mp4", "file", 50, n, 456, 256});
                    c.prepare("INSERT INTO meta(key, value) VALUES (?, ?) ON CONFLICT(key) "
                              "DO UPDATE SET value = excluded.value")
                        .bindAll("writer/" + tag, std::to_string(n))
                        .run();
                });
            } else if (mode == "counter") {
                db::writeTransaction(c, [&] {
                    const std::string value =
                        c.queryText("SELECT value FROM meta WHERE key = 'counter'");
                    const long next = (value.empty() ? 0 : std::atol(value.c_str())) + 1;
                    c.prepare("INSERT INTO meta(key, value) VALUES ('counter', ?) ON "
                              "CONFLICT(key) DO UPDATE SET value = excluded.value")
                        .bind(1, std::to_string(next))
                        .run();
                });
            } else {
                std::printf("error: unknown mode %s\n", mode.c_str());
                return 2;
            }
            std::printf("ack %ld\n", n);
            std::fflush(stdout);
        }
        std::printf("done %ld\n", n);
        return 0;
    } catch (const std::exception& e) {
        std::printf("error: %s\n", e.what());
        return 1;
    }
}
