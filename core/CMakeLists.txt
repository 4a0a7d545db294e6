# washboard_core: what every stage shares and none of them owns — interruption, atomic
# files, SHA-256, the file cache, the task pool, the program's version. No physics.
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(washboard_core STATIC ${core_sources})
target_include_directories(washboard_core PUBLIC ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_core PUBLIC OpenSSL::Crypto Threads::Threads)
target_compile_definitions(washboard_core PRIVATE WASHBOARD_VERSION="${PROJECT_VERSION}")
