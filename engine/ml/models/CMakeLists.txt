# SPDX-License-Identifier: GPL-3.0-or-later
# ResNet-18/50 trunks with torchvision's parameter names and the torch.save reader.
hp_add_ml_module(models
    SOURCES resnet.cpp statedict.cpp torchfile.cpp)
# One precompiled torch header for the module (a TU including it costs ~20 s otherwise).
target_precompile_headers(hp_ml_models PRIVATE <torch/torch.h>)
