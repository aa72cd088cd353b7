# The pipeline `scaleup verify` runs, as library code: a scene run to its end (settle, rotate,
# sample, checkpoint), many runs over the cores, and both scales of a design run and judged. It
# joins lib/dem (the runs) and lib/rsd (the curves, band and verdict), which know nothing of each
# other; the command line (tools/) keeps only options, printing and the report's files.
file(GLOB verify_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(scaleup_verify STATIC ${verify_sources})
target_include_directories(scaleup_verify PUBLIC include PRIVATE src)
target_link_libraries(scaleup_verify PUBLIC scaleup_dem scaleup_rsd scaleup_scaling
                      nlohmann_json::nlohmann_json)
# Not the hot loop (that is lib/dem's): the debug and sanitized builds compile it like tools/.
target_compile_options(scaleup_verify PRIVATE ${scaleup_cold_code_options})
target_compile_definitions(scaleup_verify PRIVATE SCALEUP_VERSION="${PROJECT_VERSION}")
