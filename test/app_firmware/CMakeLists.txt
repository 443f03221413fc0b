# The firmware's application code on the host: fix engine on the real sky (firmware catalog).
add_executable(dss_app_firmware_tests test_fix_engine.cpp test_motion_pairing.cpp test_superloop.cpp
  test_board_options.cpp test_assert_trap.cpp)
target_link_libraries(dss_app_firmware_tests PRIVATE dss_firmware_app dss_real_sky dss_hal_fake dss_host
  GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_app_firmware_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
