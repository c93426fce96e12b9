tipforge_add_benchmark(cluster_bench SOURCES cluster_bench.cpp DEPS tipforge::cluster)
