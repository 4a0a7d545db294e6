# The configuration's schema (docs/architecture.md §5): TOML and --set in, validated plain
# structs out (washboard_config). It knows the stages whose inputs it fills (fit, sim, profile's
# units and ISO classes) and nothing of the commands or the report that read it. With it, the
# rules a configuration is held to: the budget it must keep (budget.cpp) and the softness law
# it names (softness.cpp), which the pipeline's stages and the drivers both read.
file(GLOB config_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(washboard_config STATIC ${config_sources})
target_include_directories(washboard_config PUBLIC ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_config PUBLIC washboard_fit washboard_sim washboard_law washboard_core
  nlohmann_json::nlohmann_json
  PRIVATE washboard_profile tomlplusplus::tomlplusplus)
