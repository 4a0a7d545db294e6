# washboard_law: the paper's softness law as one type for fit, sim and the report (law at one
# pressure, its δH_c, the law at pressure P from a fit's P-laws, the fitted pressure range,
# the vehicle pressure M g / S), on core only, so that no stage includes another for it.
add_library(washboard_law STATIC softness_law.cpp)
target_include_directories(washboard_law PUBLIC ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_law PUBLIC washboard_core)
