add_executable(dss-bench bench_core.cpp bench_catalog.cpp)
target_link_libraries(dss-bench PRIVATE dss_core dss_sim dss_catalog_host benchmark::benchmark_main dss_warnings)
