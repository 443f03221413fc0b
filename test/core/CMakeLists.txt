add_executable(dss_core_tests
  test_frames.cpp
  test_inclinometer_model.cpp
  test_elevation_solver.cpp
  test_covariance_monte_carlo.cpp
  test_metrics.cpp
  test_no_heap.cpp)
target_link_libraries(dss_core_tests PRIVATE dss_core dss_sim dss_test_counting_new GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
