include(Catch)
# One object holds Catch2's main so that each test binary does not recompile the 17k-line header.
add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)
target_compile_options(catch_main PRIVATE ${scaleup_cold_code_options})

# A test that hangs fails. The sanitized DEM runs 10-12x slower than Release (ASan keeps GCC
# from vectorising the contact loops): the longest test takes 10 s in Release and 82 s there.
set(test_timeout_s 300)
if(SCALEUP_SANITIZE)
  set(test_timeout_s 600)
endif()

# One test binary per library (tests mirror lib/ and tools/); each folder's *.cpp go into it.
function(scaleup_test name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${name} ${srcs} $<TARGET_OBJECTS:catch_main>)
  target_link_libraries(test_${name} PRIVATE Catch2::Catch2 ${ARGN})
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${name} PRIVATE
    SCALEUP_EXE="$<TARGET_FILE:scaleup>"
    SCALEUP_DATA_DIR="${PROJECT_SOURCE_DIR}/data/experiments")
  add_dependencies(test_${name} scaleup)
  target_compile_options(test_${name} PRIVATE ${scaleup_cold_code_options})
  catch_discover_tests(test_${name} PROPERTIES TIMEOUT ${test_timeout_s})
endfunction()

scaleup_test(scaling scaleup_scaling)
scaleup_test(dem scaleup_dem OpenMP::OpenMP_CXX)
# Tests that compile lib/dem's private kernels (pair_kernel.hpp, neighbours.hpp, contact_law.hpp)
# build them with the library's own options (-march=native ...): the inline code they share with
# it is then the same code, and the pair pass under test is the one the engine runs.
get_target_property(dem_options scaleup_dem COMPILE_OPTIONS)
# They keep the build's optimisation under the sanitizers too (not scaleup_cold_code_options): a
# file's options come after its target's, so this -O2 overrides the target's -O0.
if(SCALEUP_SANITIZE)
  list(APPEND dem_options -O2)
endif()
set_source_files_properties(dem/test_pair_kernel.cpp dem/test_neighbours.cpp dem/test_chung_ooi.cpp
  PROPERTIES COMPILE_OPTIONS "${dem_options}")
scaleup_test(rsd scaleup_rsd)
scaleup_test(verify scaleup_verify)
scaleup_test(cli scaleup_report nlohmann_json::nlohmann_json)

# The fuzz targets' corpora replayed as tests (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)
