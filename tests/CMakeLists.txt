# One Catch2 executable per stage, from tests/<stage>/*.cpp; every TEST_CASE becomes a CTest
# test labelled with its stage. Tests tagged [slow] also get the label "slow", so that the
# sanitizer job can leave them out (ctest -LE slow).
include(Catch)

# The tests' own code is compiled at -O1 in a Release build: it only drives the stages'
# libraries, which keep the program's -O3, so a test runs at the program's speed, and its
# results are the same (no -ffast-math: the optimisation level does not change a floating-point
# result). -O3's inlining of Catch2's assertion macros took half of the whole build's compile time.
add_compile_options($<$<CONFIG:Release>:-O1>)
# Under the sanitizers (scripts/setup.sh: -O1 -g1 for everything) the tests' own code at -O0,
# for the same reason: the instrumented libraries keep -O1; a test unit compiles in less than
# half the time (tests/app/test_faults.cpp: 12.5 s of CPU against 28.6 s).
if(WASHBOARD_SANITIZE)
  add_compile_options(-O0)
endif()

# Catch2 3 is a compiled library (Catch2::Catch2, its main() in tests/catch_main.cpp);
# Catch2 2 is headers only.
add_library(washboard_catch_main OBJECT catch_main.cpp)
target_link_libraries(washboard_catch_main PUBLIC Catch2::Catch2)
# How the executable lists test names alone: Catch2 3 dropped --list-test-names-only.
if(Catch2_VERSION VERSION_LESS 3)
  set(list_names_only --list-test-names-only)
else()
  set(list_names_only --list-tests --verbosity quiet)
endif()
string(REPLACE ";" "\" \"" list_names_only "${list_names_only}")

foreach(stage core law fit sim profile config render report pipeline app)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp)
  if(NOT test_sources)
    continue()
  endif()
  add_executable(test_${stage} ${test_sources} $<TARGET_OBJECTS:washboard_catch_main>)
  target_include_directories(test_${stage} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Stage tests link their stage only, so that fit, sim and render build and test alone;
  # report and app tests drive the whole program.
  if(stage STREQUAL "report" OR stage STREQUAL "app")
    target_link_libraries(test_${stage} PRIVATE washboard_app)
    add_dependencies(test_${stage} washboard)
  else()
    target_link_libraries(test_${stage} PRIVATE washboard_${stage})
  endif()
  target_link_libraries(test_${stage} PRIVATE Catch2::Catch2)
  target_compile_definitions(test_${stage} PRIVATE
    WASHBOARD_SOURCE_DIR="${WASHBOARD_SOURCE_DIR}"
    WASHBOARD_BINARY="$<TARGET_FILE:washboard>"
    WASHBOARD_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
  # "~[.]" keeps hidden helper tests (run by other tests as child processes) out of CTest.
  catch_discover_tests(test_${stage}
    TEST_SPEC "~[.]"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    TEST_PREFIX "${stage}:"
    # A test that cannot run here prints tests/catch.h's WASHBOARD_SKIP marker: skipped.
    PROPERTIES LABELS ${stage} SKIP_REGULAR_EXPRESSION "washboard-test-skipped: ")
  # Catch2 2.13 does not turn tags into labels (nor does Catch2 3 without ADD_TAGS_AS_LABELS,
  # which would label every tag): tests tagged [slow] get the label "slow" from
  # a CTest include that asks the executable for them (after discovery, so the tests exist).
  # Not a second catch_discover_tests: that warns "contains no tests" while none is slow.
  file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/test_${stage}_slow_labels.cmake"
    CONTENT "execute_process(COMMAND \"$<TARGET_FILE:test_${stage}>\" \"[slow]~[.]\"
  \"${list_names_only}\" OUTPUT_VARIABLE names ERROR_QUIET)
string(REPLACE \"\\n\" \";\" names \"\${names}\")
foreach(name IN LISTS names)
  if(name)
    set_tests_properties(\"${stage}:\${name}\" PROPERTIES LABELS \"${stage};slow\")
  endif()
endforeach()
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
    "${CMAKE_CURRENT_BINARY_DIR}/test_${stage}_slow_labels.cmake")
endforeach()

# The render tests draw the made-up sample figures (tests/render_samples/).
target_link_libraries(test_render PRIVATE washboard_render_samples)

# Regression replay of the fuzz targets' findings (label "fuzz"); the libFuzzer targets
# themselves with -DWASHBOARD_FUZZ=ON.
add_subdirectory(fuzz)

if(WASHBOARD_MPI AND TARGET test_app)
  # tests/app/test_sweep_mpi.cpp runs the program under the MPI launcher found with MPI.
  target_compile_definitions(test_app PRIVATE WASHBOARD_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  # Its options depend on the launcher's version (issue 28). OpenMPI 4's mpirun (OpenRTE) takes
  # -q, which keeps its banner about a rank's non-zero exit out of stderr. OpenMPI 5's (PRRTE)
  # refuses -q and --quiet and has no way to drop that banner short of reporting the job as a
  # success (--runtime-options error-nonzero-status=false exits 0), so the test is told
  # (WASHBOARD_MPIEXEC_BANNER) to expect it after the program's own line; and its TCP
  # transport warns that it finds no pairing of this machine's interfaces, which the shared
  # memory transport alone (btl self,sm: both ranks are on this machine) avoids. On OpenMPI 4
  # that transport is called vader and btl=self,sm makes the run fail, so it is left alone.
  execute_process(COMMAND "${MPIEXEC_EXECUTABLE}" --version OUTPUT_VARIABLE _mpiexec_version
                  ERROR_QUIET TIMEOUT 30)
  set(_mpiexec_env "")
  set(_mpiexec_options "-q")
  set(_mpiexec_banner 0)
  if(_mpiexec_version MATCHES "\\(Open MPI\\) ([0-9]+)\\." AND CMAKE_MATCH_1 GREATER_EQUAL 5)
    set(_mpiexec_env "OMPI_MCA_btl=self,sm")
    set(_mpiexec_options "")
    set(_mpiexec_banner 1)
  endif()
  string(REGEX MATCH "[^\n]*" _mpiexec_version "${_mpiexec_version}")
  message(STATUS "MPI tests' launcher: ${_mpiexec_version}; environment '${_mpiexec_env}', "
                 "options '${_mpiexec_options}', banner on a failed rank ${_mpiexec_banner}")
  # On this one file: the rest of test_app is not recompiled when they change.
  set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/app/test_sweep_mpi.cpp APPEND PROPERTY COMPILE_DEFINITIONS
    WASHBOARD_MPIEXEC_ENV="${_mpiexec_env}" WASHBOARD_MPIEXEC_OPTIONS="${_mpiexec_options}"
    WASHBOARD_MPIEXEC_BANNER=${_mpiexec_banner})
endif()

# tests/app/test_code_identity.cpp runs cmake/code_identity.cmake on copies of the sources.
target_compile_definitions(test_app PRIVATE WASHBOARD_CMAKE_COMMAND="${CMAKE_COMMAND}")
