# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_heatmapoverlay SOURCES tst_heatmapoverlay.cpp LIBS handprobe::widgets)
hp_add_qtest(tst_lossplot SOURCES tst_lossplot.cpp LIBS handprobe::widgets)
hp_add_qtest(tst_launcher SOURCES tst_launcher.cpp LIBS handprobe::widgets)
add_dependencies(tst_launcher handprobe) # reads each job command's --help
hp_add_qtest(tst_trainingview SOURCES tst_trainingview.cpp LIBS handprobe::widgets)
hp_add_qtest(tst_embeddingview SOURCES tst_embeddingview.cpp LIBS handprobe::widgets)
# A tiny random ACP network (torch) computed through the heatmap view.
hp_add_qtest(tst_heatmapcompute SOURCES tst_heatmapcompute.cpp
             LIBS handprobe::widgets hp_ml_acp torch TIMEOUT 300)
target_precompile_headers(tst_heatmapcompute REUSE_FROM hp_ml_models)
add_dependencies(tst_heatmapcompute handprobe) # the --screenshot row runs it
# The neighbour panel's in-process embed job against `handprobe embed` (a random ResNet-18).
hp_add_qtest(tst_neighboursembed SOURCES tst_neighboursembed.cpp
             LIBS handprobe::widgets hp_ml_models torch opencv_imgproc TIMEOUT 300)
target_precompile_headers(tst_neighboursembed REUSE_FROM hp_ml_models)
add_dependencies(tst_neighboursembed handprobe)
