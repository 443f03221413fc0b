add_executable(dss-bench bench_core.cpp bench_catalog.cpp bench_astro.cpp)
target_link_libraries(dss-bench PRIVATE dss_core dss_sim dss_catalog_host dss_astro dss_astro_iau2000a
  benchmark::benchmark_main dss_warnings)
