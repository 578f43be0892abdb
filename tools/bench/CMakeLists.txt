# Benchmarks (DESIGN §7): Google Benchmark programs, one per capability, bench_<capability>.
# They print figures (--benchmark_format=json for machines) and are never tests.
find_package(benchmark REQUIRED)

add_executable(bench_coverage bench_coverage.cpp)
target_link_libraries(bench_coverage PRIVATE fleet_firmware fleet_coverage_reference benchmark::benchmark)
