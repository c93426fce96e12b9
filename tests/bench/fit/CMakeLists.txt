# Fit benchmarks: one primitive of 5 contact areas x 2,000 points (targets: height field <= 0.5 s,
# paper mode <= 2 s).
if(TARGET tipforge::fit)
  tipforge_add_benchmark(fit_bench SOURCES fit_bench.cpp DEPS tipforge::fit PRIVATE_HEADERS fit)
endif()
