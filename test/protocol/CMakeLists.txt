add_executable(dss_protocol_tests
  test_calibration_cov_link.cpp
  test_cobs.cpp
  test_commands.cpp
  test_crc32c.cpp
  test_frame.cpp
  test_messages.cpp
  test_nmea.cpp
  test_nmea_format.cpp)
target_link_libraries(dss_protocol_tests PRIVATE dss_protocol dss_integrity_config GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_protocol_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
