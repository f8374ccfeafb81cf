# SPDX-License-Identifier: GPL-3.0-or-later
# EPIC-STATES labelling rules (applicable states, exclusive pairs, ambiguous) and the exact
# writers of the released files (epic-states-annotations.csv, epic-states.json).
hp_add_core_module(labels
    SOURCES statelabel.cpp pythonjson.cpp epicstatesexport.cpp
    PUBLIC_LIBS hp_core_base nlohmann_json::nlohmann_json
    PRIVATE_LIBS hp_core_eval hp_core_io)
