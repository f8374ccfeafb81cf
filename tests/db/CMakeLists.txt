# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_project SOURCES tst_project.cpp LIBS handprobe::db SQLite::SQLite3)
hp_add_qtest(tst_jobrepository SOURCES tst_jobrepository.cpp LIBS handprobe::db)
