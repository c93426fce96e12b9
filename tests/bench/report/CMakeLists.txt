# Report benchmarks: mesh views (painter's algorithm) of solids and objects, height maps, and the
# whole page of the bundled example.
if(TARGET tipforge::report AND TARGET tipforge::pipeline)
  tipforge_add_benchmark(report_bench SOURCES report_bench.cpp DEPS tipforge::report tipforge::pipeline tipforge::geometry)
  target_compile_definitions(report_bench PRIVATE TIPFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
