file(GLOB report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(washboard_report STATIC ${report_sources})
target_include_directories(washboard_report PUBLIC ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_report PUBLIC washboard_fit washboard_sim washboard_render
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json OpenSSL::Crypto Threads::Threads)
target_compile_definitions(washboard_report PUBLIC WASHBOARD_VERSION="${PROJECT_VERSION}")
