file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(scaleup ${tool_sources})
target_include_directories(scaleup PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scaleup PRIVATE scaleup_scaling scaleup_dem scaleup_rsd CLI11::CLI11
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_definitions(scaleup PRIVATE SCALEUP_VERSION="${PROJECT_VERSION}")
# Under the sanitizers the command layer (options, reports) is built at -O0: CLI11 and the JSON
# library make it slow to compile at -O2, and its run time is the libraries' (which keep -O2).
if(SCALEUP_SANITIZE)
  target_compile_options(scaleup PRIVATE -O0)
endif()

# Report writers (SVG plots, atomic files) are a library so that tests can drive them directly.
file(GLOB report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_library(scaleup_report STATIC ${report_sources})
target_include_directories(scaleup_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/report)
# scaleup_scaling for InputError: an output folder the user cannot use is bad input (exit 2).
if(SCALEUP_SANITIZE)
  target_compile_options(scaleup_report PRIVATE -O0)
endif()
target_link_libraries(scaleup_report PUBLIC nlohmann_json::nlohmann_json scaleup_scaling)
target_link_libraries(scaleup PRIVATE scaleup_report)
