# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_base SOURCES tst_base.cpp LIBS hp_core_base SANITIZE)
# Module test folders (tests/core/<module>/) add their own tests.
file(GLOB hp_core_test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list_file IN LISTS hp_core_test_lists)
    get_filename_component(test_dir ${list_file} DIRECTORY)
    add_subdirectory(${test_dir})
endforeach()
