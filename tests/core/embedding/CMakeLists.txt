# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_embedding SOURCES tst_embedding.cpp LIBS hp_core_embedding SANITIZE)
