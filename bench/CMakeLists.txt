# viomc_bench: Google Benchmark programs for the hot paths (run with --benchmark_format=json).
find_package(benchmark REQUIRED)
add_executable(viomc_bench viomc_bench.cc swf_bench.cc batch_bench.cc)
target_link_libraries(viomc_bench PRIVATE viomc_experiments benchmark::benchmark)
