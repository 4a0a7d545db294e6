file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(washboard_sim STATIC ${sim_sources})
target_include_directories(washboard_sim PUBLIC ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_sim PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE PkgConfig::FFTW OpenMP::OpenMP_CXX)
