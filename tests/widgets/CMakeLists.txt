# SPDX-License-Identifier: GPL-3.0-or-later
hp_add_qtest(tst_jobrunner SOURCES tst_jobrunner.cpp LIBS handprobe::widgets)
hp_add_qtest(tst_shellmodels SOURCES tst_shellmodels.cpp LIBS handprobe::widgets)
# Area test folders (tests/widgets/<area>/) add their own tests.
file(GLOB hp_widget_test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list_file IN LISTS hp_widget_test_lists)
    get_filename_component(test_dir ${list_file} DIRECTORY)
    add_subdirectory(${test_dir})
endforeach()
