# SPDX-License-Identifier: GPL-3.0-or-later
# State-sensitive features (reference §3, §4, §8): heads, losses, augmentations, datasets and
# samplers, the trainer and its checkpoints, embeddings and the linear probe.
# libjpeg(-turbo) directly for decoding only the crops of a strip a sample needs (strips.cpp).
find_package(JPEG REQUIRED)
hp_add_ml_module(states
    SOURCES augment.cpp checkpoint.cpp dataset.cpp embedder.cpp heads.cpp linearprobe.cpp
            loader.cpp losses.cpp samplerng.cpp samplers.cpp statecrops.cpp statemodel.cpp
            statesconfig.cpp strips.cpp trainer.cpp
    PUBLIC_LIBS hp_ml_models hp_core_tracks hp_core_imaging hp_core_eval
                hp_core_io hp_core_video hp_core_labels opencv_core
    PRIVATE_LIBS hp_ml_base opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json
                 JPEG::JPEG)
target_precompile_headers(hp_ml_states REUSE_FROM hp_ml_models)
