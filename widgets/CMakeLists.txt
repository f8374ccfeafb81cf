# SPDX-License-Identifier: GPL-3.0-or-later
# handprobe::widgets: Qt 6 Widgets on top of the engine's torch-free facades and the db.
# QCustomPlot is private: only widgets/plots/ includes qcustomplot.h.
set(CMAKE_AUTOMOC ON)
file(GLOB_RECURSE hp_widgets_sources CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
hp_add_library(hp_widgets ALIAS widgets
    SOURCES ${hp_widgets_sources}
    INCLUDE_DIR ${PROJECT_SOURCE_DIR}
    PUBLIC_LIBS Qt6::Widgets handprobe::core handprobe::ml handprobe::db
    PRIVATE_LIBS Qt6::Concurrent Qt6::PrintSupport Qt6::Svg QCustomPlotQt6::QCustomPlotQt6 opencv_imgproc)
