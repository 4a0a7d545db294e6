# The application layer: the `washboard` program (main.cpp: the command line, exit codes)
# and one thin driver per subcommand (washboard_app), over the configuration (config/) and
# the report's pipeline (pipeline/).

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER app_sources EXCLUDE REGEX "/main\\.cpp$")
add_library(washboard_app STATIC ${app_sources})
target_include_directories(washboard_app PUBLIC ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_app PUBLIC washboard_pipeline washboard_config
  washboard_report washboard_fit washboard_sim washboard_profile washboard_render washboard_core
  nlohmann_json::nlohmann_json)

add_executable(washboard main.cpp)
target_link_libraries(washboard PRIVATE washboard_app CLI11::CLI11)
# The program is build/washboard, as the README and the contract say.
set_target_properties(washboard PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
