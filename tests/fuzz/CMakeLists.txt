# Fuzz targets of the readers that take hostile input (issue 17): tipforge's own mesh readers
# (PLY, OFF, OBJ, STL), the job loader and the stage-file readers (clusters.json, design.json,
# solids.json, plan.json); seeds in corpus/<target>/.
# - Ordinary builds: fuzz_<t>_replay runs each target on its corpus and on deterministic variants
#   of it (replay_main.cpp), as a CTest test.
# - -DTIPFORGE_BUILD_FUZZERS=ON with clang: libFuzzer binaries fuzz_<t> (ASan + UBSan), and a CTest
#   test fuzz_<t>_run fuzzing each for TIPFORGE_FUZZ_SECONDS. See docs/contributing.md, "Fuzzing".
set(TIPFORGE_FUZZ_SECONDS 5 CACHE STRING "Seconds each fuzz_<t>_run test fuzzes")
# libFuzzer's own seed, fixed so that a CI run is reproducible (a finding reruns the same way).
set(TIPFORGE_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the fuzz_<t>_run tests")
set(fuzz_targets ply off obj stl job clusters design solids plan)
set(fuzz_libs_clusters tipforge::stage_files)
set(fuzz_libs_design tipforge::stage_files)
set(fuzz_libs_solids tipforge::stage_files)
set(fuzz_libs_plan tipforge::plan)
if(TIPFORGE_BUILD_FUZZERS)
  add_custom_target(fuzzers)  # every libFuzzer binary, for `cmake --build … --target fuzzers`
endif()
foreach(t ${fuzz_targets})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp)
  if(TIPFORGE_BUILD_FUZZERS)
    set(exe fuzz_${t})
    add_executable(${exe} ${source})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers ${exe})
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus_${t})
    add_test(NAME fuzz_${t}_run
             COMMAND ${exe} -max_total_time=${TIPFORGE_FUZZ_SECONDS} -seed=${TIPFORGE_FUZZ_SEED} -rss_limit_mb=2048 -timeout=10
                     -print_final_stats=1 ${CMAKE_CURRENT_BINARY_DIR}/corpus_${t}
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  else()
    set(exe fuzz_${t}_replay)
    add_executable(${exe} ${source} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    add_test(NAME ${exe} COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  endif()
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
  target_link_libraries(${exe} PRIVATE tipforge::io ${fuzz_libs_${t}} tipforge_warnings)
endforeach()
