# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_roiraster SOURCES tst_roiraster.cpp LIBS hp_core_roi hp_core_imaging SANITIZE)
hp_add_qtest(tst_roicoco SOURCES tst_roicoco.cpp LIBS hp_core_roi SANITIZE)
hp_add_qtest(tst_roiediting SOURCES tst_roiediting.cpp LIBS hp_core_roi SANITIZE)
hp_add_qtest(tst_roirepository SOURCES tst_roirepository.cpp LIBS handprobe::db SANITIZE)
