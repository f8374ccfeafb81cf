# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_ml_module(base SOURCES runtime.cpp PRIVATE_LIBS ${CMAKE_DL_LIBS})
