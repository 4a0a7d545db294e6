file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/detail/*.cpp)
list(FILTER sim_sources EXCLUDE REGEX "/mpi_sweep\\.cpp$")  # only with WASHBOARD_MPI, below
add_library(washboard_sim STATIC ${sim_sources})
target_include_directories(washboard_sim PUBLIC ${WASHBOARD_INCLUDE_ROOT})
# profile: the road's spectra are the measured profiles' (one normalisation, one peak finder).
# Eigen (the implicit integrator's LU, sim/quasi_static.cpp), FFTW and threads (the sweep's
# workers) are used inside the library only: no sim header includes them. No OpenMP: sim has
# no parallel region, and -fopenmp would only let Eigen thread its products.
target_link_libraries(washboard_sim PUBLIC washboard_core washboard_law nlohmann_json::nlohmann_json
                      PRIVATE washboard_profile Eigen3::Eigen PkgConfig::FFTW Threads::Threads)
# The hot loops select between computed values (softness line, clamps, max(0, F)); under
# the default -ftrapping-math GCC will not if-convert them and the loops stay scalar. No
# code here reads floating-point exception flags, so results are unchanged.
target_compile_options(washboard_sim PRIVATE -fno-trapping-math)
# The MacCormack kernel and the quasi-static contact loop are built a second time for AVX2 and
# chosen at run time. AVX2 only, no FMA: the same IEEE operations as the baseline build, so the
# same bits.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|i[3-6]86")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/detail/maccormack_kernel_avx2.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/detail/contact_kernel_avx2.cpp
                              PROPERTIES COMPILE_OPTIONS "-mavx2")
endif()

if(WASHBOARD_MPI)
  # The MPI sweep driver; without the option the program has no MPI dependency at all.
  target_sources(washboard_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep.cpp)
  target_link_libraries(washboard_sim PUBLIC MPI::MPI_CXX)
  target_compile_definitions(washboard_sim PUBLIC WASHBOARD_HAVE_MPI)
endif()
