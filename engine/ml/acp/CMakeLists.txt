# SPDX-License-Identifier: GPL-3.0-or-later
# ACP, affordances via context prediction (reference §5): data generation, the two-head
# network and its losses, training, the GUN-71 grasp classifier, dense ROI / grasp /
# affordance inference (slow and fast paths), and the progressive heatmap predictor.
hp_add_ml_module(acp
    SOURCES
        graspclasses.cpp
        acpgeometry.cpp
        acpsampler.cpp
        acpdataset.cpp
        acptrainer.cpp
        detail/framesequence.cpp
        detail/acpnet.cpp
        detail/acplosses.cpp
        detail/acpbatch.cpp
        detail/modelcheckpoint.cpp
        graspclassifier.cpp
        heatmapaccumulator.cpp
        acppredictor.cpp
        heatmappredictor.cpp
        roievaluation.cpp
    PUBLIC_LIBS hp_ml_states hp_ml_models hp_core_tracks hp_core_eval hp_core_imaging hp_core_geom opencv_core
    PRIVATE_LIBS hp_ml_base hp_core_io hp_core_video opencv_imgproc opencv_imgcodecs
                 nlohmann_json::nlohmann_json)
# The module's folder sorts before models/, so the shared torch PCH is attached once every
# module exists.
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR}
               CALL target_precompile_headers hp_ml_acp REUSE_FROM hp_ml_models)
