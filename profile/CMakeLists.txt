# washboard_profile: a measured road profile analysed without any model — the strict reader,
# the displacement PSD (ISO 8608 units), the ISO 8608 class, the IRI (ASTM E1926) and the
# profile.json result. Depends on nothing of fit or sim (the sim may reuse the spectrum).
file(GLOB profile_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(washboard_profile STATIC ${profile_sources})
target_include_directories(washboard_profile PUBLIC ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_profile PUBLIC washboard_core nlohmann_json::nlohmann_json
  PRIVATE Eigen3::Eigen PkgConfig::FFTW)
