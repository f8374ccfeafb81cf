# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_heatmapoverlay SOURCES tst_heatmapoverlay.cpp LIBS handprobe::widgets)
hp_add_qtest(tst_lossplot SOURCES tst_lossplot.cpp LIBS handprobe::widgets)
hp_add_qtest(tst_launcher SOURCES tst_launcher.cpp LIBS handprobe::widgets)
hp_add_qtest(tst_trainingview SOURCES tst_trainingview.cpp LIBS handprobe::widgets)
hp_add_qtest(tst_embeddingview SOURCES tst_embeddingview.cpp LIBS handprobe::widgets)
