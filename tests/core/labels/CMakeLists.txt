# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_statelabel SOURCES tst_statelabel.cpp LIBS hp_core_labels hp_core_io SANITIZE)
hp_add_qtest(tst_labelrepository SOURCES tst_labelrepository.cpp LIBS handprobe::db SANITIZE)
