# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_cosineindex SOURCES tst_cosineindex.cpp LIBS hp_core_neighbours)
