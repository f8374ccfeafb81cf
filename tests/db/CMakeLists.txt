# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_project SOURCES tst_project.cpp LIBS handprobe::db SQLite::SQLite3 SANITIZE)
hp_add_qtest(tst_jobrepository SOURCES tst_jobrepository.cpp LIBS handprobe::db SANITIZE)

# Fault and load harnesses: writer child processes killed with SIGKILL at random points, and
# several processes writing one project at once.
add_executable(hp_dbwriter dbwriter.cpp)
target_link_libraries(hp_dbwriter PRIVATE handprobe::db)
foreach(test tst_crashsafety tst_concurrency)
    hp_add_qtest(${test} SOURCES ${test}.cpp LIBS handprobe::db TIMEOUT 600)
    target_compile_definitions(${test} PRIVATE HP_DBWRITER="$<TARGET_FILE:hp_dbwriter>")
    add_dependencies(${test} hp_dbwriter)
endforeach()
hp_add_qtest(tst_storagefaults SOURCES tst_storagefaults.cpp LIBS handprobe::db)
add_dependencies(tst_storagefaults handprobe)
target_compile_definitions(tst_storagefaults PRIVATE HP_DBWRITER="$<TARGET_FILE:hp_dbwriter>")
add_dependencies(tst_storagefaults hp_dbwriter)
hp_add_qtest(tst_evalrunrepository SOURCES tst_evalrunrepository.cpp LIBS handprobe::db)
