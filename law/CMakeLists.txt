# washboard_law: the paper's softness law as fit and sim both use it (its crossover δH_c and
# the vehicle pressure M g / S), header only, so that neither stage includes the other.
add_library(washboard_law INTERFACE)
target_include_directories(washboard_law INTERFACE ${WASHBOARD_INCLUDE_ROOT})
target_link_libraries(washboard_law INTERFACE washboard_core)
