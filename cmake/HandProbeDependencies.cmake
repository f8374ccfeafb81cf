# SPDX-License-Identifier: GPL-3.0-or-later
# Every dependency is a Debian 12 package; packaging/dev.sh installs them.
find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(LibLZMA REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Concurrent PrintSupport Svg Test)
find_package(QCustomPlotQt6 REQUIRED)
find_package(Torch REQUIRED)

# tcmalloc: glibc malloc page-faults on large tensors (2.2x on batch-256 inference here).
find_library(HP_TCMALLOC_LIBRARY NAMES tcmalloc_minimal libtcmalloc_minimal.so.4)

# FAISS (Debian libfaiss-dev, a static library needing OpenMP, BLAS and LAPACK): optional
# approximate nearest-neighbour search behind `handprobe neighbours --faiss`.
set(HP_WITH_FAISS AUTO CACHE STRING "Build the FAISS neighbour search: AUTO (when found), ON, OFF")
set_property(CACHE HP_WITH_FAISS PROPERTY STRINGS AUTO ON OFF)
set(HP_FAISS_FOUND OFF)
if(NOT HP_WITH_FAISS STREQUAL "OFF")
    find_path(HP_FAISS_INCLUDE_DIR faiss/IndexFlat.h)
    find_library(HP_FAISS_LIBRARY faiss)
    find_package(OpenMP QUIET COMPONENTS CXX)
    find_package(LAPACK QUIET) # finds BLAS too
    if(HP_FAISS_INCLUDE_DIR AND HP_FAISS_LIBRARY AND OpenMP_CXX_FOUND AND LAPACK_FOUND)
        add_library(hp_faiss INTERFACE IMPORTED)
        target_include_directories(hp_faiss SYSTEM INTERFACE ${HP_FAISS_INCLUDE_DIR})
        target_link_libraries(hp_faiss INTERFACE ${HP_FAISS_LIBRARY} OpenMP::OpenMP_CXX
                                                 ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})
        set(HP_FAISS_FOUND ON)
    elseif(HP_WITH_FAISS STREQUAL "ON")
        message(FATAL_ERROR "HP_WITH_FAISS=ON but FAISS, OpenMP or LAPACK was not found "
                            "(apt-get install libfaiss-dev)")
    endif()
endif()
message(STATUS "FAISS neighbour search: ${HP_FAISS_FOUND}")
