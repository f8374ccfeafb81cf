# SPDX-License-Identifier: GPL-3.0-or-later
# ACP (engine/ml/acp). The data test needs no network; the others run tiny ResNet-18 networks.
hp_add_qtest(tst_acpdata SOURCES tst_acpdata.cpp LIBS hp_ml_acp hp_core_eval)
hp_add_qtest(tst_acpmodel SOURCES tst_acpmodel.cpp LIBS hp_ml_acp torch TIMEOUT 600)
target_precompile_headers(tst_acpmodel REUSE_FROM hp_ml_models)
hp_add_qtest(tst_acpinference SOURCES tst_acpinference.cpp LIBS hp_ml_acp torch TIMEOUT 600)
target_precompile_headers(tst_acpinference REUSE_FROM hp_ml_models)
