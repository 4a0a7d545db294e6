add_executable(washboard main.cpp)
target_link_libraries(washboard PRIVATE washboard_report CLI11::CLI11)
# The program is build/washboard, as the README and the contract say.
set_target_properties(washboard PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
