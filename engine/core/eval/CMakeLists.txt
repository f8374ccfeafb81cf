# SPDX-License-Identifier: GPL-3.0-or-later
# The paper's three benchmarks (reference.md §4.3, §6, §7) with the reference evaluators'
# exact semantics: EPIC-ROI AP, GAO mAP and the EPIC-STATES metric.
hp_add_core_module(eval
    SOURCES
        averageprecision.cpp
        benchmarksplit.cpp
        framepool.cpp
        gaobenchmark.cpp
        numpyargsort.cpp
        roibenchmark.cpp
        statesbenchmark.cpp
        statesmetric.cpp
    PUBLIC_LIBS hp_core_base hp_core_imaging hp_core_io opencv_core nlohmann_json::nlohmann_json)
