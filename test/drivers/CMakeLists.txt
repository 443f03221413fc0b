# Drivers, HAL backends and emulators: parser unit tests, drivers on the fake port, and drivers
# against the emulators over real ptys / TCP with and without injected faults.
add_executable(dss_driver_tests
  test_nsp_parser.cpp
  test_st16rt_result.cpp
  test_st16rt_driver.cpp
  test_d801_parser.cpp
  test_d801_driver.cpp
  test_hal.cpp
  test_usb_bridge.cpp
  test_emulators.cpp
  test_request_cycle.cpp)
target_link_libraries(dss_driver_tests PRIVATE dss_drivers dss_emulators dss_hal_fake dss_hal_posix
  dss_hal_libusb
  GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_driver_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_executable(dss_driver_pty_tests test_drivers_pty.cpp)
target_link_libraries(dss_driver_pty_tests PRIVATE dss_drivers dss_emulators dss_hal_posix
  GTest::gtest_main dss_warnings)
# Real ptys with real-time timeouts, with and without injected wire faults: they run alone
# (RUN_SERIAL, so a parallel test cannot starve them) and in the Release pass of scripts/test only
# (label `slow`), not under the sanitizers, whose slowdown turns timeouts into losses.
gtest_discover_tests(dss_driver_pty_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS slow TIMEOUT 120 RUN_SERIAL TRUE)
# The MCU UART backend's logic, compiled for the host against a register block in RAM.
target_sources(dss_driver_tests PRIVATE ${PROJECT_SOURCE_DIR}/hal/mcu/cmsdk_uart.cpp
  ${PROJECT_SOURCE_DIR}/hal/mcu/cmsdk_watchdog.cpp)
target_include_directories(dss_driver_tests PRIVATE ${PROJECT_SOURCE_DIR}/hal)

# `dss probe` against the emulators started from the command line, as the README shows.
add_test(NAME drivers.probe_against_emulators
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/probe_cli_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(drivers.probe_against_emulators PROPERTIES LABELS unit TIMEOUT 60)

# Readings delivered against byte-error rate (scripts/noise-sweep plots it): nothing wrong is ever
# delivered, and a clean link delivers every reading.
add_executable(dss_noise_sweep noise_sweep.cpp)
target_link_libraries(dss_noise_sweep PRIVATE dss_drivers dss_emulators dss_hal_fake dss_warnings)
add_test(NAME drivers.noise_sweep_delivers_nothing_wrong
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/noise-sweep --bin ${CMAKE_BINARY_DIR}/bin
          --requests 300 --no-figure)
set_tests_properties(drivers.noise_sweep_delivers_nothing_wrong PROPERTIES LABELS unit TIMEOUT 120)
