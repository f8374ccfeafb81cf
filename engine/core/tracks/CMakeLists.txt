# SPDX-License-Identifier: GPL-3.0-or-later
# Track mining (reference §1a, §2.1-§2.4): hand-object association, Hungarian linking,
# object and hand tracks, ACP frames, hand motion.
hp_add_core_module(tracks
    SOURCES acpframes.cpp assignmentsolver.cpp association.cpp boxsmoothing.cpp
            handmotion.cpp handtracks.cpp medianfilter.cpp minedtrack.cpp objecttracker.cpp
            sampling.cpp sanitize.cpp trackhands.cpp
    PUBLIC_LIBS hp_core_geom hp_core_base)
