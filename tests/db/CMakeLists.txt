# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_project SOURCES tst_project.cpp LIBS handprobe::db SQLite::SQLite3 SANITIZE)
hp_add_qtest(tst_jobrepository SOURCES tst_jobrepository.cpp LIBS handprobe::db SANITIZE)

# The crash-safety harness: a writer child process killed with SIGKILL at random points.
add_executable(hp_crashwriter crashwriter.cpp)
target_link_libraries(hp_crashwriter PRIVATE handprobe::db)
hp_add_qtest(tst_crashsafety SOURCES tst_crashsafety.cpp LIBS handprobe::db TIMEOUT 600)
target_compile_definitions(tst_crashsafety PRIVATE HP_CRASHWRITER="$<TARGET_FILE:hp_crashwriter>")
add_dependencies(tst_crashsafety hp_crashwriter)
