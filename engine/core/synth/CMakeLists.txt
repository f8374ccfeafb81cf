# SPDX-License-Identifier: GPL-3.0-or-later
# The synthetic egocentric kitchen world behind `handprobe synth`: scene model, animation,
# rendering, detection simulation, ground truth, and the generator that writes it all.
hp_add_core_module(synth
    SOURCES
        rng.cpp
        synthconfig.cpp
        shape.cpp
        sceneobject.cpp
        objectgeometry.cpp
        handgeometry.cpp
        kitchen.cpp
        script.cpp
        scene.cpp
        renderer.cpp
        detectionsimulator.cpp
        groundtruthrecorder.cpp
        worldgenerator.cpp
    PUBLIC_LIBS hp_core_geom hp_core_base opencv_core
    PRIVATE_LIBS hp_core_io hp_core_roi hp_core_video opencv_imgproc opencv_imgcodecs
                 nlohmann_json::nlohmann_json Threads::Threads)
