# Solid benchmarks: one fingertip at the 0.2 mm print resolution, booleans and validation included
# (target <= 3 s on 2 cores).
if(TARGET tipforge::solid)
  tipforge_add_benchmark(solid_bench SOURCES solid_bench.cpp DEPS tipforge::solid)
  target_compile_definitions(solid_bench PRIVATE TIPFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
