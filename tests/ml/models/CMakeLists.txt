# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_resnet SOURCES tst_resnet.cpp LIBS hp_ml_models torch)
target_precompile_headers(tst_resnet REUSE_FROM hp_ml_models)
hp_add_qtest(tst_torchfile SOURCES tst_torchfile.cpp LIBS hp_ml_models torch)
target_precompile_headers(tst_torchfile REUSE_FROM hp_ml_models)
