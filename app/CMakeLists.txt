# SPDX-License-Identifier: GPL-3.0-or-later
# The one executable. GUI wiring lives here, headless commands in cli/ (one file per area in
# cli/commands/, each registering itself), so both share the engine, db and widgets.
set(CMAKE_AUTOMOC ON)
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/app/version.h @ONLY)
file(GLOB_RECURSE hp_app_sources CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_executable(handprobe ${hp_app_sources})
target_include_directories(handprobe PRIVATE ${PROJECT_SOURCE_DIR}
                                             ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(handprobe PRIVATE
    handprobe::widgets handprobe::ml handprobe::db handprobe::core
    Qt6::Widgets nlohmann_json::nlohmann_json)
hp_add_resources(handprobe)
if(HP_TCMALLOC_LIBRARY AND NOT HP_SANITIZE)
    # Link tcmalloc even though no symbol is referenced directly: it replaces malloc.
    target_link_options(handprobe PRIVATE "LINKER:--no-as-needed")
    target_link_libraries(handprobe PRIVATE ${HP_TCMALLOC_LIBRARY})
endif()
install(TARGETS handprobe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
