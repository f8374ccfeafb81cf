# SPDX-License-Identifier: GPL-3.0-or-later
# bench_gui_research: event-loop stalls of the training, heatmap and embedding views while a
# compute job keeps both cores busy; t-SNE/PCA map times. Run by hand, never in ctest.
add_executable(bench_gui_research bench_gui_research.cpp)
set_target_properties(bench_gui_research PROPERTIES AUTOMOC ON)
target_link_libraries(bench_gui_research PRIVATE handprobe::widgets handprobe::db handprobe::core
    Qt6::Widgets)
# bench_heatmap_preview: coarse-preview and final latency of in-process heatmaps from an ACP
# checkpoint (cold, warm, cache hit), GUI-thread cost of pasting and colour-mapping a map.
add_executable(bench_heatmap_preview bench_heatmap_preview.cpp)
target_link_libraries(bench_heatmap_preview PRIVATE handprobe::widgets handprobe::db Qt6::Widgets
    Qt6::Test)
# bench_gui_tour: the research GUI end to end on a demo project, driven like a user through
# the real MainWindow (compiled in from app/); started jobs run the handprobe built here.
add_executable(bench_gui_tour bench_gui_tour.cpp ${PROJECT_SOURCE_DIR}/app/mainwindow.cpp
    ${PROJECT_SOURCE_DIR}/app/mainwindow.h ${PROJECT_SOURCE_DIR}/app/settings.cpp
    ${PROJECT_SOURCE_DIR}/app/settings.h ${PROJECT_SOURCE_DIR}/app/scrubproxies.cpp
    ${PROJECT_SOURCE_DIR}/app/scrubproxies.h)
set_target_properties(bench_gui_tour PROPERTIES AUTOMOC ON)
target_include_directories(bench_gui_tour PRIVATE ${PROJECT_SOURCE_DIR}
    ${CMAKE_BINARY_DIR}/app/include)
target_compile_definitions(bench_gui_tour PRIVATE HP_HANDPROBE="$<TARGET_FILE:handprobe>")
target_link_libraries(bench_gui_tour PRIVATE handprobe::widgets handprobe::db handprobe::core
    Qt6::Widgets)
hp_add_resources(bench_gui_tour)
add_dependencies(bench_gui_tour handprobe)
