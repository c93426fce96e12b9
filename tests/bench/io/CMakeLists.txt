# Mesh I/O benchmarks: load_mesh on a generated 1,000,000-triangle binary STL (target <= 1.5 s).
if(TARGET tipforge::io)
  tipforge_add_benchmark(io_bench SOURCES mesh_io_bench.cpp DEPS tipforge::io)
endif()
