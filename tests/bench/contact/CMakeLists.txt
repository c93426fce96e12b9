# Contact benchmarks: the difference matrix of 100 areas of about 2,000 points (target <= 1 s on 2 cores).
if(TARGET tipforge::contact)
  tipforge_add_benchmark(contact_bench SOURCES contact_bench.cpp DEPS tipforge::contact)
endif()
