# Stability benchmarks: the pull test of one grasp (contacts + six LPs on about 2,500 contact
# points, target <= 20 ms on one core), its LPs alone, and 32 perturbed executions.
if(TARGET tipforge::stability)
  tipforge_add_benchmark(stability_bench SOURCES stability_bench.cpp DEPS tipforge::stability
                         PRIVATE_HEADERS stability)
endif()
