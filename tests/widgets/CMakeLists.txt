# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_jobrunner SOURCES tst_jobrunner.cpp LIBS handprobe::widgets)
hp_add_qtest(tst_shellmodels SOURCES tst_shellmodels.cpp LIBS handprobe::widgets)
