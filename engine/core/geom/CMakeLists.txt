# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_core_module(geom
    SOURCES box.cpp detections.cpp
    PUBLIC_LIBS hp_core_base)
