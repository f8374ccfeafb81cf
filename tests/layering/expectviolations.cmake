# SPDX-License-Identifier: GPL-3.0-or-later
# Runs the checker on the fixture tree and passes only if it fails and names every rule.
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${ROOT} -P ${CHECKER}
    RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(result EQUAL 0)
    message(FATAL_ERROR "the layering checker accepted a tree that breaks the rules")
endif()
foreach(expected
        "engine/core/usesqt.cpp: Qt header in the engine"
        "widgets/usestorch.cpp: Torch header outside engine/ml"
        "engine/ml/publicfacade.h: Torch header in a public engine/ml header")
    string(FIND "${err}" "${expected}" at)
    if(at EQUAL -1)
        message(FATAL_ERROR "the checker missed: ${expected}\nit said:\n${err}")
    endif()
endforeach()
message(STATUS "checker reported every planted violation")
