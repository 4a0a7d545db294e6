# The configuration's schema (docs/architecture.md §5): TOML and --set in, validated plain
# structs out (washboard_config). It knows the stages whose inputs it fills (fit, sim, profile's
# units and ISO classes) and nothing of the commands or the report that read it.
file(GLOB config_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(washboard_config STATIC ${config_sources})
target_include_directories(washboard_config PUBLIC ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_config PUBLIC washboard_fit washboard_sim washboard_core
  PRIVATE washboard_profile tomlplusplus::tomlplusplus)
