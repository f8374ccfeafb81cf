# SPDX-License-Identifier: GPL-3.0-or-later
# handprobe::ml: models, training and inference. LibTorch is linked PRIVATE and included only
# from .cpp files here (and ml/detail/); public headers are torch-free facades.
hp_add_library(hp_ml ALIAS ml
    SOURCES runtime.cpp
    INCLUDE_DIR ${PROJECT_SOURCE_DIR}/engine
    PUBLIC_LIBS handprobe::core
    PRIVATE_LIBS torch ${CMAKE_DL_LIBS})
