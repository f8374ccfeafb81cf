# SPDX-License-Identifier: GPL-3.0-or-later
# Embedding crops to files (reference §4.2, §8): the one path of `handprobe embed` and the
# GUI's "Embed with checkpoint…" (project strip crops or a folder of images -> X.npy + index).
hp_add_ml_module(embedding
    SOURCES cropembedding.cpp embeddingfiles.cpp
    PUBLIC_LIBS hp_ml_states hp_core_io opencv_core
    PRIVATE_LIBS opencv_imgproc opencv_imgcodecs)
