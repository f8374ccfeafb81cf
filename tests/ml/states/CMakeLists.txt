# SPDX-License-Identifier: GPL-3.0-or-later
# Tiny models and images (32x32, a few steps): seconds of CPU each on an idle machine; the
# generous timeouts are for a loaded one.
foreach(name tst_losses tst_augment tst_samplers tst_trainer)
    hp_add_qtest(${name} SOURCES ${name}.cpp LIBS hp_ml_states torch TIMEOUT 900
                 ENV "QTEST_FUNCTION_TIMEOUT=900000")
    target_precompile_headers(${name} REUSE_FROM hp_ml_models)
endforeach()
