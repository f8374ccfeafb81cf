# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(HandProbe
    VERSION 0.1.0
    DESCRIPTION "Learn how objects work by watching hands in egocentric video"
    HOMEPAGE_URL "https://github.com/handprobe/handprobe"
    LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HP_BUILD_TESTS "Build the test suite" ON)
option(HP_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(HP_BUILD_FUZZ "Build libFuzzer harnesses (needs clang)" OFF)
option(HP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Batches of a target's sources compiled as one unit: the torch modules then parse LibTorch's
# headers once per batch instead of once per file (686 -> 235 CPU-s for acp, states and
# models). It needs names unique across a target's sources; turn it off for quick edit-compile
# rounds on one file.
option(HP_UNITY_BUILD "Compile each target's sources in batches (unity build)" ON)
set(CMAKE_UNITY_BUILD ${HP_UNITY_BUILD})
set(HP_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Benchmark annotations read by tests (skipped when absent)")

include(GNUInstallDirs)
include(cmake/HandProbeTargets.cmake)
include(cmake/HandProbeDependencies.cmake)

# Torch and Qt both define `slots`; the whole project uses Q_SLOTS/Q_SIGNALS/Q_EMIT.
add_compile_definitions(QT_NO_KEYWORDS)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(HP_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(engine)
add_subdirectory(db)
add_subdirectory(widgets)
add_subdirectory(resources)
add_subdirectory(app)
add_subdirectory(packaging)
if(HP_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(HP_BUILD_BENCH)
    add_subdirectory(bench)
endif()

if(HP_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_subdirectory(fuzz)
endif()
