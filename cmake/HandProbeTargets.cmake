# SPDX-License-Identifier: GPL-3.0-or-later
# Target helpers: every library gets a handprobe:: alias and one-way, explicit link lines.

# hp_add_library(<target> ALIAS <name> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...]
#                [INCLUDE_DIR <dir>])
function(hp_add_library target)
    cmake_parse_arguments(ARG "" "ALIAS;INCLUDE_DIR" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
    add_library(${target} STATIC ${ARG_SOURCES})
    if(ARG_ALIAS)
        add_library(handprobe::${ARG_ALIAS} ALIAS ${target})
    endif()
    if(ARG_INCLUDE_DIR)
        target_include_directories(${target} PUBLIC ${ARG_INCLUDE_DIR})
    endif()
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
endfunction()

# hp_add_qtest(<name> SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s] [ENV ...] [SANITIZE])
# One Qt Test executable per test class, run headless. SANITIZE puts the test in the set the
# `asan` preset builds and runs (engine and db unit tests: parsers, storage, algorithms).
add_custom_target(hp_sanitized_tests)
function(hp_add_qtest name)
    cmake_parse_arguments(ARG "SANITIZE" "TIMEOUT" "SOURCES;LIBS;LABELS;ENV" ${ARGN})
    if(ARG_SANITIZE)
        list(APPEND ARG_LABELS sanitize)
    endif()
    add_executable(${name} ${ARG_SOURCES})
    if(ARG_SANITIZE)
        add_dependencies(hp_sanitized_tests ${name})
    endif()
    target_link_libraries(${name} PRIVATE Qt6::Test ${ARG_LIBS})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
    target_compile_definitions(${name} PRIVATE
        HP_SHARED_DATA_DIR="${HP_SHARED_DATA_DIR}"
        HP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
        HP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        HP_BINARY_DIR="${PROJECT_BINARY_DIR}"
        HP_EXECUTABLE="$<TARGET_FILE:handprobe>")
    set_target_properties(${name} PROPERTIES AUTOMOC ON)
    if(NOT ARG_TIMEOUT)
        set(ARG_TIMEOUT 300)
    endif()
    add_test(NAME ${name} COMMAND ${name})
    # Qt Test stops a single test function after 5 minutes by default; ctest's TIMEOUT is the
    # budget that counts, so one long function (the demo end to end) may use all of it.
    math(EXPR function_timeout_ms "${ARG_TIMEOUT} * 1000")
    set_tests_properties(${name} PROPERTIES
        TIMEOUT ${ARG_TIMEOUT}
        LABELS "${ARG_LABELS}"
        ENVIRONMENT
            "QT_QPA_PLATFORM=offscreen;HP_QUIET=1;QTEST_FUNCTION_TIMEOUT=${function_timeout_ms};${ARG_ENV}")
endfunction()
