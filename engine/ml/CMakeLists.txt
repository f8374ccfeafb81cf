# SPDX-License-Identifier: GPL-3.0-or-later
# handprobe::ml: models, training and inference, as modules like engine/core (base, models,
# states, acp, ...). LibTorch is linked PRIVATE and included only from .cpp files and
# ml/<module>/detail/; public headers are torch-free facades.

function(hp_add_ml_module name)
    cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
    hp_add_library(hp_ml_${name}
        SOURCES ${ARG_SOURCES}
        INCLUDE_DIR ${PROJECT_SOURCE_DIR}/engine
        PUBLIC_LIBS handprobe::core ${ARG_PUBLIC_LIBS}
        PRIVATE_LIBS torch ${ARG_PRIVATE_LIBS})
    set_property(GLOBAL APPEND PROPERTY HP_ML_MODULES hp_ml_${name})
endfunction()

file(GLOB hp_ml_module_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list_file IN LISTS hp_ml_module_lists)
    get_filename_component(module_dir ${list_file} DIRECTORY)
    add_subdirectory(${module_dir})
endforeach()

add_library(hp_ml INTERFACE)
add_library(handprobe::ml ALIAS hp_ml)
get_property(hp_ml_modules GLOBAL PROPERTY HP_ML_MODULES)
target_link_libraries(hp_ml INTERFACE ${hp_ml_modules})
