add_executable(dss-bench bench_core.cpp)
target_link_libraries(dss-bench PRIVATE dss_core dss_sim benchmark::benchmark_main dss_warnings)
