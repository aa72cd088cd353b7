file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(scaleup ${tool_sources})
target_include_directories(scaleup PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scaleup PRIVATE scaleup_scaling scaleup_dem scaleup_rsd scaleup_verify CLI11::CLI11
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_definitions(scaleup PRIVATE SCALEUP_VERSION="${PROJECT_VERSION}")
target_compile_options(scaleup PRIVATE ${scaleup_cold_code_options})

# Report writers (SVG plots, atomic files) are a library so that tests can drive them directly.
file(GLOB report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_library(scaleup_report STATIC ${report_sources})
target_include_directories(scaleup_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/report)
target_compile_options(scaleup_report PRIVATE ${scaleup_cold_code_options})
# scaleup_scaling for InputError: an output folder the user cannot use is bad input (exit 2).
target_link_libraries(scaleup_report PUBLIC nlohmann_json::nlohmann_json scaleup_scaling)
target_link_libraries(scaleup PRIVATE scaleup_report)
