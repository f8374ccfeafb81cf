# SPDX-License-Identifier: GPL-3.0-or-later
# Readers and writers of the data formats HandProbe exchanges: the safe unpickler, HOA
# protobuf detections, NumPy .npy, LZMA, GAO and ACP pickles, CSV and the EPIC annotation files.
hp_add_core_module(io
    SOURCES ndarray.cpp pyvalue.cpp pickle.cpp protowire.cpp hoa.cpp npy.cpp xz.cpp gao.cpp
            acp.cpp csv.cpp epic.cpp
    PUBLIC_LIBS hp_core_geom hp_core_base opencv_core
    PRIVATE_LIBS LibLZMA::LibLZMA)
