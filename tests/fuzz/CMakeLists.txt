# libFuzzer targets over the input readers (issue 15), and the replay of their corpora.
#
# One source per target, fuzz_<name>.cpp, defines LLVMFuzzerTestOneInput. It is built twice:
#  - with SCALEUP_FUZZ (clang++, its own build dir; tools/fuzz.sh): fuzz_<name>, linked with
#    libFuzzer's main;
#  - in every other build: test_fuzz_<name>, linked with replay_main.cpp, which gives it each file
#    of corpus/<name>/ once; ctest runs that as fuzz_corpus_<name>. A crash reproducer saved in
#    corpus/<name>/ is therefore a failing test from then on, in the Release and sanitizer builds.
set(fuzz_targets lab_case proposal scene quantity checkpoint_header)
# calibrate's measured CSV is read in tools/, with lib/rsd's statistics: built apart from the rest.
set(csv_reader ${PROJECT_SOURCE_DIR}/tools/measured_csv.cpp)

if(SCALEUP_FUZZ)
  # Of lib/dem only the readers: scene.cpp (read_scene) and what it checks a scene with,
  # material.cpp (the time-step plan), normal_damping.cpp (the damping that plan's bound uses) and
  # run_size.cpp (the run's memory and steps); and checkpoint_header.cpp. None includes OpenMP;
  # the kernel is not built. A reader that starts calling another lib/dem file fails to link here:
  # add that file.
  set(dem ${PROJECT_SOURCE_DIR}/lib/dem)
  add_library(scaleup_dem_readers STATIC ${dem}/src/scene.cpp ${dem}/src/material.cpp
    ${dem}/src/normal_damping.cpp ${dem}/src/run_size.cpp ${dem}/src/checkpoint_header.cpp)
  target_include_directories(scaleup_dem_readers PUBLIC ${dem}/include PRIVATE ${dem}/src)
  target_link_libraries(scaleup_dem_readers PUBLIC scaleup_scaling Eigen3::Eigen)
  foreach(name ${fuzz_targets})
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE scaleup_dem_readers)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_executable(fuzz_measured_csv fuzz_measured_csv.cpp ${csv_reader})
  target_include_directories(fuzz_measured_csv PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_link_libraries(fuzz_measured_csv PRIVATE scaleup_rsd scaleup_scaling)
  target_link_options(fuzz_measured_csv PRIVATE -fsanitize=fuzzer)
else()
  foreach(name ${fuzz_targets})
    add_executable(test_fuzz_${name} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(test_fuzz_${name} PRIVATE scaleup_dem)
    add_test(NAME fuzz_corpus_${name}
             COMMAND test_fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus_${name} PROPERTIES TIMEOUT 300)
  endforeach()
  add_executable(test_fuzz_measured_csv fuzz_measured_csv.cpp replay_main.cpp ${csv_reader})
  target_include_directories(test_fuzz_measured_csv PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_link_libraries(test_fuzz_measured_csv PRIVATE scaleup_rsd scaleup_scaling)
  add_test(NAME fuzz_corpus_measured_csv
           COMMAND test_fuzz_measured_csv ${CMAKE_CURRENT_SOURCE_DIR}/corpus/measured_csv)
  set_tests_properties(fuzz_corpus_measured_csv PROPERTIES TIMEOUT 300)
endif()
