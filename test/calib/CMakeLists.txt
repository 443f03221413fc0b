add_library(dss_calib_testing STATIC synthetic_campaign.cpp)
target_include_directories(dss_calib_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dss_calib_testing PUBLIC dss_calib dss_sim PRIVATE dss_warnings)

add_executable(dss_calib_tests
  test_residual_model.cpp
  test_parameters.cpp
  test_calibrate.cpp
  test_result_json.cpp)
target_link_libraries(dss_calib_tests PRIVATE dss_calib_testing GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_calib_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Monte Carlo over repeated campaigns: seconds, so it runs in the Release pass only.
add_executable(dss_calib_mc_tests test_calibrate_monte_carlo.cpp)
target_link_libraries(dss_calib_mc_tests PRIVATE dss_calib_testing GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_calib_mc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow)
