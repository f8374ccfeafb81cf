# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_neighbourseval SOURCES tst_neighbourseval.cpp LIBS handprobe::widgets)
