# SPDX-License-Identifier: GPL-3.0-or-later
# Tests of the executable itself: they run the built `handprobe` headless.
hp_add_qtest(tst_cli SOURCES tst_cli.cpp LIBS handprobe::db hp_core_video TIMEOUT 1200)
# videofixtures.h: tiny pattern videos for the scrub proxy commands.
target_include_directories(tst_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/video)
add_dependencies(tst_cli handprobe)
hp_add_qtest(tst_guiscreenshot SOURCES tst_guiscreenshot.cpp LIBS handprobe::db Qt6::Gui)
add_dependencies(tst_guiscreenshot handprobe)
# Long jobs under faults: kill/resume of training, failing items in mine and import (torch only
# to compare checkpoint tensors).
hp_add_qtest(tst_jobfaults SOURCES tst_jobfaults.cpp
    LIBS handprobe::db handprobe::core hp_ml_states hp_ml_acp torch opencv_imgcodecs
         opencv_imgproc TIMEOUT 600)
target_precompile_headers(tst_jobfaults REUSE_FROM hp_ml_models)
add_dependencies(tst_jobfaults handprobe)
# The batch exports (crops, heatmaps, embeddings, metrics) on a tiny mined project.
hp_add_qtest(tst_exportcommands SOURCES tst_exportcommands.cpp
    LIBS handprobe::db handprobe::widgets hp_core_io hp_core_video nlohmann_json::nlohmann_json
         opencv_imgcodecs)
target_include_directories(tst_exportcommands PRIVATE ${PROJECT_SOURCE_DIR}/bench/tracks)
add_dependencies(tst_exportcommands handprobe)
# Sharded batch runs and merge-shards, resumable and --keep-going inference (tiny world).
hp_add_qtest(tst_shards SOURCES tst_shards.cpp
    LIBS handprobe::db handprobe::core nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(tst_shards handprobe)
