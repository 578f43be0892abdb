# Benchmarks (docs/design.md §7): Google Benchmark programs, one per capability, bench_<capability>.
# They print figures (--benchmark_format=json for machines) and are never tests.
find_package(benchmark REQUIRED)

add_executable(bench_coverage bench_coverage.cpp)
target_link_libraries(bench_coverage PRIVATE fleet_firmware fleet_coverage_reference benchmark::benchmark)

# UGV-shaped dense QP: per-solve p50/p99/max, cold vs warm, 8 and 16 rows.
add_executable(bench_qp bench_qp.cpp)
target_link_libraries(bench_qp PRIVATE fleet_firmware benchmark::benchmark)

# SaSTL monitor per tick vs n = 10..10000 agents, next to a naive O(n)-per-query scan; uses the
# host-only 8192-per-type monitor build and the scaled synthetic worlds of tests/monitor.
add_executable(bench_monitor bench_monitor.cpp)
target_link_libraries(bench_monitor PRIVATE fleet_monitor_testkit_wide benchmark::benchmark)

# SecOC per frame: the truncated SipHash-2-4 MAC, and a protected frame's send + verify through
# two SecOcPorts on the loopback bus (vs an unprotected frame passing through).
add_executable(bench_secoc bench_secoc.cpp)
target_link_libraries(bench_secoc PRIVATE fleet_firmware fleet_hal_loopback benchmark::benchmark)

# tools/run_tests builds them with host-release's release tests (tests/CMakeLists.txt).
if(TARGET release_checks)
    add_dependencies(release_checks bench_coverage bench_qp bench_monitor bench_secoc)
endif()
