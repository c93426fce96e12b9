# Geometry benchmarks: sample 1,000,000 surface points (target <= 0.5 s); build an AABB tree on
# about 1,000,000 triangles and cast 100,000 lines with all hits (target <= 3 s together).
if(TARGET tipforge::geometry)
  tipforge_add_benchmark(geometry_bench SOURCES geometry_bench.cpp DEPS tipforge::geometry)
  target_include_directories(geometry_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/geometry)
endif()
