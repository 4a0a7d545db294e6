# Made-up figure data (every figure type) for the golden-checksum tests (test_render) and
# the render benchmark (bench_render): fixtures, so not in the program's render library.
add_library(washboard_render_samples STATIC render_samples.cpp)
target_include_directories(washboard_render_samples PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(washboard_render_samples PUBLIC washboard_render)
