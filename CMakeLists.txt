cmake_minimum_required(VERSION 3.25)
project(washboard VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WASHBOARD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(WASHBOARD_MPI "Build the MPI sweep driver (OpenMPI)" OFF)
option(WASHBOARD_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(WASHBOARD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# Machine-specific code (-march=native) would make pixels and numbers depend on the CPU
# that compiled them; the hot loops are written to vectorise with the baseline ISA plus
# what this option allows.
option(WASHBOARD_NATIVE "Compile with -march=native" OFF)
# The GL backends compiled in (render/CMakeLists.txt): auto = every one found.
set(WASHBOARD_GL "auto" CACHE STRING "GL backends: auto, osmesa or egl")
set_property(CACHE WASHBOARD_GL PROPERTY STRINGS auto osmesa egl)
if(NOT WASHBOARD_GL MATCHES "^(auto|osmesa|egl)$")
  message(FATAL_ERROR "WASHBOARD_GL must be auto, osmesa or egl (got '${WASHBOARD_GL}')")
endif()

if(WASHBOARD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Under the sanitizers GCC 12 flags std::regex's own states (libstdc++'s
  # regex_automaton.h, reached through library headers) as maybe uninitialised;
  # GCC documents that -fsanitize=address can give such false positives.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  # Clang's UBSan checks float-to-integer casts too; the one a library header we cannot
  # change makes is listed, with its reason, in tests/sanitizer/ubsan.ignore.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/tests/sanitizer/ubsan.ignore)
  endif()
endif()
if(WASHBOARD_NATIVE)
  add_compile_options(-march=native)
endif()
add_compile_options(-Wall -Wextra)
# GCC 12 reports false -Wrestrict positives inside <string> for chains of operator+ (GCC bug
# 105329); they say nothing about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
# Aggregates are initialised with their leading members and the rest left to their default
# member initialisers, on purpose.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wno-missing-field-initializers)
endif()

find_package(Ceres 2.1 REQUIRED)
# No version in find_package: Eigen 3.4's package (Debian 12, 13) accepts 3.x requests only,
# Eigen 5's (Debian testing) a "3.3" request from 3.3.x only.
find_package(Eigen3 REQUIRED NO_MODULE)
if(Eigen3_VERSION VERSION_LESS 3.3)
  message(FATAL_ERROR "washboard needs Eigen 3.3 or newer (found ${Eigen3_VERSION})")
endif()
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Threads REQUIRED)
if(WASHBOARD_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# Headers are included as "fit/x.h", "sim/x.h", ... from the repository root.
set(WASHBOARD_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
set(WASHBOARD_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(core)
add_subdirectory(law)
add_subdirectory(fit)
add_subdirectory(sim)
add_subdirectory(profile)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(config)
add_subdirectory(pipeline)
add_subdirectory(app)

include(CTest)
if(BUILD_TESTING OR WASHBOARD_BENCH)
  add_subdirectory(tests/render_samples)
endif()
if(BUILD_TESTING)
  # Catch2 2.13 (Debian 12) or 3 (Debian 13 and newer): tests/catch.h includes whichever is
  # installed. No version in find_package: each major version's package refuses the other's.
  find_package(Catch2 REQUIRED)
  if(Catch2_VERSION VERSION_LESS 2.13)
    message(FATAL_ERROR "The tests need Catch2 2.13 or 3 (found ${Catch2_VERSION})")
  endif()
  add_subdirectory(tests)
endif()
if(WASHBOARD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
