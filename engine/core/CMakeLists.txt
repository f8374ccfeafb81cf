# SPDX-License-Identifier: GPL-3.0-or-later
# handprobe::core is the union of small modules, one folder each (base, geom, io, video, ...).
# Each folder's CMakeLists defines hp_core_<folder> with hp_add_core_module() and states its
# dependencies on sibling modules; nothing here lists them, so modules stay independent.
# No Qt and no Torch anywhere below this folder (tests/layering enforces it).

function(hp_add_core_module name)
    cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
    hp_add_library(hp_core_${name}
        SOURCES ${ARG_SOURCES}
        INCLUDE_DIR ${PROJECT_SOURCE_DIR}/engine
        PUBLIC_LIBS ${ARG_PUBLIC_LIBS}
        PRIVATE_LIBS ${ARG_PRIVATE_LIBS})
    set_property(GLOBAL APPEND PROPERTY HP_CORE_MODULES hp_core_${name})
endfunction()

file(GLOB hp_core_module_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list_file IN LISTS hp_core_module_lists)
    get_filename_component(module_dir ${list_file} DIRECTORY)
    add_subdirectory(${module_dir})
endforeach()

add_library(hp_core INTERFACE)
add_library(handprobe::core ALIAS hp_core)
get_property(hp_core_modules GLOBAL PROPERTY HP_CORE_MODULES)
target_link_libraries(hp_core INTERFACE ${hp_core_modules})
