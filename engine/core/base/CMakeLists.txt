# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_core_module(base
    SOURCES error.cpp feedback.cpp log.cpp text.cpp files.cpp shard.cpp threadpriority.cpp
    PUBLIC_LIBS Threads::Threads)
