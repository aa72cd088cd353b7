cmake_minimum_required(VERSION 3.25)
project(scaleup VERSION 0.1.0 LANGUAGES CXX)

# Checking builds, each in its own build directory (tools/sanitize.sh, tools/fuzz.sh):
# SCALEUP_SANITIZE builds everything, tests included, with GCC's AddressSanitizer and
# UndefinedBehaviorSanitizer; SCALEUP_FUZZ builds only the libFuzzer targets of tests/fuzz and
# what they read with (clang++ only).
option(SCALEUP_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(SCALEUP_FUZZ "Build only the libFuzzer targets (tests/fuzz); needs clang++" OFF)

# Release unless told otherwise: the DEM kernel is useless at -O0 and the tests would take hours.
# The checking builds default to RelWithDebInfo: -O2 keeps the DEM tests fast enough under the
# sanitizers, and the debug lines give a report its file:line (only lines: -g1, below).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  if(SCALEUP_SANITIZE OR SCALEUP_FUZZ)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  else()
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)

# A sanitizer finding must end the process (-fno-sanitize-recover), so that its test, and CI, fail.
# -g1 keeps only the line tables a report's file:line needs; full -g of the Eigen and Catch2
# headers makes the build slower and larger for nothing the reports use.
set(scaleup_sanitizer_flags -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
if(SCALEUP_SANITIZE AND SCALEUP_FUZZ)
  message(FATAL_ERROR "SCALEUP_SANITIZE and SCALEUP_FUZZ are separate builds; pick one")
endif()
if(SCALEUP_SANITIZE)
  # GCC's -fsanitize=undefined leaves out float-cast-overflow (a double converted to an integer
  # that cannot hold it: the wrap of issue 15's kind 2), which clang's includes; added here.
  list(PREPEND scaleup_sanitizer_flags -fsanitize=address,undefined,float-cast-overflow)
  add_compile_options(${scaleup_sanitizer_flags})
  add_link_options(${scaleup_sanitizer_flags})
  # Linked at fixed addresses: a sanitized executable carries about 2 million pointers in its
  # checks' static data, which the loader of a position-independent one relocates at every start
  # (0.30 s for `scaleup --version`, 0.17 s without), and the suite starts about a thousand.
  add_link_options(-no-pie)
endif()
# Code that is never a run's hot part (test code, Catch's main, the command layer) builds at -O0
# under the sanitizers: CLI11, Catch2 and the JSON library make it twice as slow to compile at
# -O2, and a run's time is the libraries' (which keep the build's -O2). Empty otherwise.
set(scaleup_cold_code_options "")
if(SCALEUP_SANITIZE)
  set(scaleup_cold_code_options -O0)
endif()

# The fuzz build: lib/scaling and the few lib/dem readers the targets call (tests/fuzz), built
# with coverage instrumentation (fuzzer-no-link; each target links libFuzzer's own main). It
# needs neither OpenMP, GSL, CLI11 nor Catch2, and stops here.
if(SCALEUP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SCALEUP_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined ${scaleup_sanitizer_flags})
  add_link_options(-fsanitize=address,undefined ${scaleup_sanitizer_flags})
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(GSL REQUIRED)
  add_subdirectory(lib/scaling)
  add_subdirectory(lib/rsd)
  add_subdirectory(tests/fuzz)
  return()
endif()

# Everything comes from Debian packages; nothing is downloaded or vendored.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# Upstream first: each library may only use the ones listed before it. scaling -> dem -> rsd is
# not a chain: rsd knows nothing of DEM; lib/verify joins them, and the tools call it.
add_subdirectory(lib/scaling)
add_subdirectory(lib/dem)
add_subdirectory(lib/rsd)
add_subdirectory(lib/verify)
add_subdirectory(tools)
add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  find_package(Catch2 2.13 REQUIRED)
  add_subdirectory(tests)
endif()
