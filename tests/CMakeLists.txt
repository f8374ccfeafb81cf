# SPDX-License-Identifier: GPL-3.0-or-later
# One folder per area (core, ml, db, widgets, app, layering); each lists its Qt Test classes
# with hp_add_qtest(). Tests that read ../shared/data skip cleanly when it is absent.
file(GLOB hp_test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list_file IN LISTS hp_test_lists)
    get_filename_component(test_dir ${list_file} DIRECTORY)
    add_subdirectory(${test_dir})
endforeach()
