# SPDX-License-Identifier: GPL-3.0-or-later
# Icons and styles, compiled into a target as Qt resources (one resource per concern).
# hp_add_resources(<target>) is called by app/ for the executable.
set(HP_RESOURCES_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
function(hp_add_resources target)
    file(GLOB icons CONFIGURE_DEPENDS ${HP_RESOURCES_DIR}/icons/*.svg)
    file(GLOB styles CONFIGURE_DEPENDS ${HP_RESOURCES_DIR}/styles/*.qss)
    qt_add_resources(${target} "icons" PREFIX "/" BASE ${HP_RESOURCES_DIR}
        FILES ${icons})
    qt_add_resources(${target} "styles" PREFIX "/" BASE ${HP_RESOURCES_DIR}
        FILES ${styles})
endfunction()
