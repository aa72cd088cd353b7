file(GLOB dem_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(scaleup_dem STATIC ${dem_sources})
target_include_directories(scaleup_dem PUBLIC include PRIVATE src)
target_link_libraries(scaleup_dem PUBLIC scaleup_scaling Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX)
# The contact loop is the whole cost of a run: built for the host's vector units (FMA, AVX2) it
# runs 1.35x faster (bench_slice). Every machine builds its own binary; turn this off to build
# one that must run elsewhere.
option(SCALEUP_NATIVE "Build the DEM kernel with -march=native" ON)
if(SCALEUP_NATIVE)
  target_compile_options(scaleup_dem PRIVATE -march=native)
endif()
target_compile_options(scaleup_dem PRIVATE -fno-math-errno)
# GCC 12 reports its own AVX-512 intrinsics (masked gathers and extracts with an undefined
# pass-through) as "may be used uninitialized" in the loops it vectorises with -march=native;
# the warning is about the compiler's header, not this code.
target_compile_options(scaleup_dem PRIVATE -Wno-maybe-uninitialized)
