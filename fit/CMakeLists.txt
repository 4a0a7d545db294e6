file(GLOB fit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(washboard_fit STATIC ${fit_sources})
target_include_directories(washboard_fit PUBLIC ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_fit PUBLIC washboard_core washboard_law Ceres::ceres Eigen3::Eigen nlohmann_json::nlohmann_json)
