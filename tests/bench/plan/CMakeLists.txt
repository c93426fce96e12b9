# Planner benchmarks: one plan (L = 3, iter = 10, one tip pair + the flat baseline, collisions on)
# on a 16k-triangle YCB object (target <= 1 s wall on 2 cores) and on the same object subdivided to
# about 1,000,000 triangles (target <= 10 s, peak memory <= 2 GB). Needs ../shared/data.
if(TARGET tipforge::plan AND TARGET tipforge::pipeline)
  tipforge_add_benchmark(plan_bench SOURCES plan_bench.cpp DEPS tipforge::plan tipforge::pipeline)
  target_compile_definitions(plan_bench PRIVATE TIPFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             TIPFORGE_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endif()
# The τ nearest-node search alone (no shared data needed).
if(TARGET tipforge::plan)
  tipforge_add_benchmark(plan_tip_bench SOURCES tip_bench.cpp DEPS tipforge::plan PRIVATE_HEADERS plan)
  target_compile_definitions(plan_tip_bench PRIVATE TIPFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
