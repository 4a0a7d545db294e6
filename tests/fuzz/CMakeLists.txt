# Fuzz targets (tests/fuzz/fuzz_<target>.cpp) and their regression replay.
#
# Ordinary build (any compiler): fuzz_replay_<target> feeds every file of
# regression/<target>/ and seeds/<target>/ to the same LLVMFuzzerTestOneInput, as a CTest
# test labelled "fuzz". With -DWASHBOARD_FUZZ=ON (clang): fuzz_<target> is the libFuzzer
# binary; run it as scripts/fuzz.sh does.
#
# The libFuzzer targets compile the few sources they exercise directly instead of linking the
# stage libraries: the fuzz build then needs neither Ceres nor OSMesa instrumented. The
# replays link the libraries (below).
set(fuzz_targets consolidation_csv config_toml set_override profile_data compare_summary
  compare_png)
set(fuzz_core_input_sources
  ${WASHBOARD_SOURCE_DIR}/core/input_error.cpp ${WASHBOARD_SOURCE_DIR}/core/input_file.cpp
  ${WASHBOARD_SOURCE_DIR}/core/number_text.cpp ${WASHBOARD_SOURCE_DIR}/core/message_text.cpp)
set(fuzz_input_sources ${WASHBOARD_SOURCE_DIR}/fit/input_error.cpp ${fuzz_core_input_sources})
set(fuzz_sources_consolidation_csv
  ${WASHBOARD_SOURCE_DIR}/fit/consolidation_data.cpp ${fuzz_input_sources})
set(fuzz_config_sources
  ${WASHBOARD_SOURCE_DIR}/config/config.cpp ${WASHBOARD_SOURCE_DIR}/config/vehicle_road.cpp
  ${WASHBOARD_SOURCE_DIR}/config/cases_sweep.cpp ${WASHBOARD_SOURCE_DIR}/config/report_tables.cpp
  ${WASHBOARD_SOURCE_DIR}/config/overrides.cpp ${WASHBOARD_SOURCE_DIR}/core/sha256.cpp
  ${WASHBOARD_SOURCE_DIR}/config/budget.cpp ${WASHBOARD_SOURCE_DIR}/sim/sweep_parameters.cpp
  ${WASHBOARD_SOURCE_DIR}/sim/cost.cpp ${WASHBOARD_SOURCE_DIR}/sim/grid.cpp
  ${WASHBOARD_SOURCE_DIR}/sim/stability.cpp ${WASHBOARD_SOURCE_DIR}/sim/traffic.cpp
  ${WASHBOARD_SOURCE_DIR}/sim/phase.cpp ${WASHBOARD_SOURCE_DIR}/sim/parameters.cpp
  ${WASHBOARD_SOURCE_DIR}/sim/traffic_clock.cpp ${WASHBOARD_SOURCE_DIR}/sim/run_plan.cpp
  ${WASHBOARD_SOURCE_DIR}/law/softness_law.cpp
  ${WASHBOARD_SOURCE_DIR}/profile/profile_data.cpp ${WASHBOARD_SOURCE_DIR}/profile/iso8608.cpp
  ${fuzz_input_sources})
set(fuzz_sources_config_toml ${fuzz_config_sources})
set(fuzz_sources_set_override ${fuzz_config_sources})
set(fuzz_sources_profile_data ${WASHBOARD_SOURCE_DIR}/profile/profile_data.cpp
  ${fuzz_core_input_sources} ${WASHBOARD_SOURCE_DIR}/core/interrupt.cpp)
# compare's inputs: a summary.json and the paths it names; a figure PNG.
set(fuzz_sources_compare_summary ${WASHBOARD_SOURCE_DIR}/report/detail/report_reader.cpp
  ${WASHBOARD_SOURCE_DIR}/core/interrupt.cpp)
set(fuzz_sources_compare_png ${WASHBOARD_SOURCE_DIR}/render/image.cpp
  ${WASHBOARD_SOURCE_DIR}/core/atomic_file.cpp ${WASHBOARD_SOURCE_DIR}/core/sha256.cpp
  ${WASHBOARD_SOURCE_DIR}/core/task_pool.cpp ${WASHBOARD_SOURCE_DIR}/core/interrupt.cpp)

function(washboard_fuzz_executable name target)
  target_include_directories(${name} PRIVATE ${WASHBOARD_INCLUDE_ROOT} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE OpenSSL::Crypto)
  if(target STREQUAL "compare_summary")
    target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
    return()
  endif()
  if(target STREQUAL "compare_png")
    target_link_libraries(${name} PRIVATE PNG::PNG Threads::Threads)
    return()
  endif()
  if(NOT target STREQUAL "consolidation_csv" AND NOT target STREQUAL "profile_data")
    # The system toml++ library, as the program links it. Compiled header-only with UBSan,
    # toml++ 3.3.0 reaches __builtin_unreachable() on some non-ASCII code points
    # (upstream issues #190, #295; regression/set_override/toml-unreachable-whitespace);
    # toml_unicode_check below shows that the Debian library turns every one of them into
    # a clean parse error.
    # Eigen: the speed distribution's Gauss-Hermite nodes (sim/traffic.cpp).
    target_link_libraries(${name} PRIVATE tomlplusplus::tomlplusplus Eigen3::Eigen)
  endif()
endfunction()

# The replays link the stage libraries the program's build compiles anyway: the same
# objects instead of a second (and, under the sanitizers, a third) copy of their sources (CI
# time). The libFuzzer targets below still compile the sources they exercise directly.
set(fuzz_replay_library_consolidation_csv washboard_fit)
set(fuzz_replay_library_config_toml washboard_config)
set(fuzz_replay_library_set_override washboard_config)
set(fuzz_replay_library_profile_data washboard_profile)
set(fuzz_replay_library_compare_summary washboard_report)
set(fuzz_replay_library_compare_png washboard_render)
foreach(target ${fuzz_targets})
  add_executable(fuzz_replay_${target} replay_main.cpp fuzz_${target}.cpp)
  target_link_libraries(fuzz_replay_${target} PRIVATE ${fuzz_replay_library_${target}})
  washboard_fuzz_executable(fuzz_replay_${target} ${target})
  add_test(NAME "fuzz: replay ${target}"
    COMMAND fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/regression/${target}
            ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${target})
  set_tests_properties("fuzz: replay ${target}" PROPERTIES LABELS fuzz)

  if(WASHBOARD_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "WASHBOARD_FUZZ needs clang: configure with CC=clang CXX=clang++")
    endif()
    add_executable(fuzz_${target} fuzz_${target}.cpp ${fuzz_sources_${target}})
    washboard_fuzz_executable(fuzz_${target} ${target})
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined
      -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endforeach()

# Every code point after "key = 1 " and elsewhere, through the system toml++: a parse
# error or a value, never a crash (see above).
add_executable(toml_unicode_check toml_unicode_check.cpp)
target_link_libraries(toml_unicode_check PRIVATE tomlplusplus::tomlplusplus)
add_test(NAME "fuzz: toml++ non-ASCII code points" COMMAND toml_unicode_check)
set_tests_properties("fuzz: toml++ non-ASCII code points" PROPERTIES LABELS fuzz)
