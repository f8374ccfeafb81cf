# SPDX-License-Identifier: GPL-3.0-or-later
# Pillow-exact image operations (resize, crop, Gaussian/box blur) and a fast PNG decoder, for
# evaluation and for crops/patches that must match the reference's Pillow preprocessing.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
hp_add_core_module(imaging
    SOURCES pngreader.cpp pillowresample.cpp pillowblur.cpp
    PUBLIC_LIBS hp_core_base opencv_core
    PRIVATE_LIBS PkgConfig::LIBDEFLATE)
