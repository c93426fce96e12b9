# What --plate adds to `tipforge design`: the plate of four tips (target <= 2 s).
if(TARGET tipforge::print AND TARGET tipforge::solid)
  tipforge_add_benchmark(print_bench SOURCES plate_bench.cpp DEPS tipforge::print tipforge::solid)
  target_compile_definitions(print_bench PRIVATE TIPFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
