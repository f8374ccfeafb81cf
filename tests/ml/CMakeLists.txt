# SPDX-License-Identifier: GPL-3.0-or-later
# engine/ml tests, one folder per module (tests/ml/<module>/), each with its own CMakeLists.
file(GLOB hp_ml_test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list_file IN LISTS hp_ml_test_lists)
    get_filename_component(test_dir ${list_file} DIRECTORY)
    add_subdirectory(${test_dir})
endforeach()
