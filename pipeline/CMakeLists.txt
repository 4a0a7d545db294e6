# The report's pipeline (washboard_pipeline): the stages `washboard report` runs, in order
# (report.cpp), and the computations the sweep and fit commands share with it (sweep.h,
# fit.h). Composes fit, sim, profile and report; read by the drivers in app/.
file(GLOB pipeline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(washboard_pipeline STATIC ${pipeline_sources})
target_include_directories(washboard_pipeline PUBLIC ${WASHBOARD_INCLUDE_ROOT})
# The identity of the code that computes the cached runs (pipeline/code_identity.h), refreshed
# at every build: sim's sources and what they include, the compiler and the flags sim is built
# with, and the libraries whose numbers it uses. The C library too: its libm's results.
execute_process(COMMAND getconf GNU_LIBC_VERSION OUTPUT_VARIABLE libc_version
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
set(sim_identity_header ${CMAKE_CURRENT_BINARY_DIR}/generated/sim_code_identity.h)
set(sim_toolchain "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_SYSTEM_PROCESSOR}"
    " ${libc_version} build ${CMAKE_BUILD_TYPE} flags ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}}"
    " options $<JOIN:$<TARGET_PROPERTY:washboard_sim,COMPILE_OPTIONS>, >"
    " definitions $<JOIN:$<TARGET_PROPERTY:washboard_sim,COMPILE_DEFINITIONS>, >"
    " fftw ${FFTW_VERSION} eigen ${Eigen3_VERSION} json ${nlohmann_json_VERSION}")
string(JOIN "" sim_toolchain ${sim_toolchain})
add_custom_target(washboard_sim_identity
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${WASHBOARD_SOURCE_DIR} -DROOTS=sim
          -DNAME=WASHBOARD_SIM_CODE_IDENTITY -DOUTPUT=${sim_identity_header}
          -DTOOLCHAIN=${sim_toolchain} -P ${WASHBOARD_SOURCE_DIR}/cmake/code_identity.cmake
  BYPRODUCTS ${sim_identity_header}
  COMMENT "" VERBATIM)
# The same for the fit the report caches (the fit stage, pipeline/fit.h): fit's and law's
# sources and what they include, their compile options and definitions, and Ceres and Eigen,
# whose numbers it uses (nlohmann_json: the cache's encoding, fit/report_codec.h).
set(fit_identity_header ${CMAKE_CURRENT_BINARY_DIR}/generated/fit_code_identity.h)
set(fit_toolchain "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_SYSTEM_PROCESSOR}"
    " ${libc_version} build ${CMAKE_BUILD_TYPE} flags ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}}"
    " options $<JOIN:$<TARGET_PROPERTY:washboard_fit,COMPILE_OPTIONS>, >"
    " definitions $<JOIN:$<TARGET_PROPERTY:washboard_fit,COMPILE_DEFINITIONS>, >"
    " law options $<JOIN:$<TARGET_PROPERTY:washboard_law,COMPILE_OPTIONS>, >"
    " definitions $<JOIN:$<TARGET_PROPERTY:washboard_law,COMPILE_DEFINITIONS>, >"
    " ceres ${Ceres_VERSION} eigen ${Eigen3_VERSION} json ${nlohmann_json_VERSION}")
string(JOIN "" fit_toolchain ${fit_toolchain})
add_custom_target(washboard_fit_identity
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${WASHBOARD_SOURCE_DIR} -DROOTS=fit|law
          -DNAME=WASHBOARD_FIT_CODE_IDENTITY -DOUTPUT=${fit_identity_header}
          -DTOOLCHAIN=${fit_toolchain} -P ${WASHBOARD_SOURCE_DIR}/cmake/code_identity.cmake
  BYPRODUCTS ${fit_identity_header}
  COMMENT "" VERBATIM)
add_dependencies(washboard_pipeline washboard_sim_identity washboard_fit_identity)
target_include_directories(washboard_pipeline PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(washboard_pipeline PUBLIC washboard_config
  washboard_report washboard_fit washboard_sim washboard_profile washboard_render washboard_core
  nlohmann_json::nlohmann_json)
