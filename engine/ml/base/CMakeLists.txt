# SPDX-License-Identifier: GPL-3.0-or-later
# What every model module shares: the LibTorch runtime set-up, the observer every trainer
# reports through (trainingobserver.h) and, in detail/, the ReduceLROnPlateau scheduler of
# the probe, ACP and GUN-71 training.
hp_add_ml_module(base SOURCES runtime.cpp detail/plateau.cpp PRIVATE_LIBS ${CMAKE_DL_LIBS})
