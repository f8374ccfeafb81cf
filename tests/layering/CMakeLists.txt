# SPDX-License-Identifier: GPL-3.0-or-later
# The layering rules as tests: engine/ and db/ include no Qt header; nothing outside engine/ml
# includes Torch; engine/ml's public headers are torch-free.
add_test(NAME layering
    COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/checklayering.cmake)
# The checker itself must catch a violation: run it on fixtures that break each rule.
add_test(NAME layering_checker_catches_violations
    COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixtures
            -DCHECKER=${CMAKE_CURRENT_SOURCE_DIR}/checklayering.cmake
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expectviolations.cmake)
