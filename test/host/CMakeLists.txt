add_executable(dss_host_tests test_frame_json.cpp)
target_link_libraries(dss_host_tests PRIVATE dss_host GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_host_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
