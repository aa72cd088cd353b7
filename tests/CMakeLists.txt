include(Catch)
# One object holds Catch2's main so that each test binary does not recompile the 17k-line header.
add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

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
  catch_discover_tests(test_${name} PROPERTIES TIMEOUT 300)
endfunction()

scaleup_test(scaling scaleup_scaling)
scaleup_test(dem scaleup_dem OpenMP::OpenMP_CXX)
# Tests that compile lib/dem's private kernels (pair_kernel.hpp, neighbours.hpp, contact_law.hpp)
# build them with the library's own options (-march=native ...): the inline code they share with
# it is then the same code, and the pair pass under test is the one the engine runs.
get_target_property(dem_options scaleup_dem COMPILE_OPTIONS)
set_source_files_properties(dem/test_pair_kernel.cpp dem/test_neighbours.cpp dem/test_chung_ooi.cpp
  PROPERTIES COMPILE_OPTIONS "${dem_options}")
scaleup_test(rsd scaleup_rsd)
scaleup_test(cli scaleup_report nlohmann_json::nlohmann_json)

# The fuzz targets' corpora replayed as tests (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)
