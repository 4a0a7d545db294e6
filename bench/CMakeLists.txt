# One Google Benchmark program per bench/bench_<stage>[_what].cpp, linked to that stage.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX MATCH "^bench_([a-z]+)" _ ${name})
  set(stage ${CMAKE_MATCH_1})
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE washboard_${stage} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE WASHBOARD_SOURCE_DIR="${WASHBOARD_SOURCE_DIR}")
endforeach()
# The render benchmark draws the made-up sample figures (tests/render_samples/).
target_link_libraries(bench_render PRIVATE washboard_render_samples)
