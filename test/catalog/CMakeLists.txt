# The host catalog (V <= 9) and the firmware catalog define the same functions, so each has its
# own test executable.
set(DSS_FIRMWARE_CATALOG_BUDGET_BYTES "114688" CACHE STRING "Flash budget of the firmware star catalog (bytes)")

add_executable(dss_catalog_tests test_catalog_host.cpp test_catalog_source.cpp test_identify.cpp)
target_compile_definitions(dss_catalog_tests PRIVATE DSS_STARS_DAT="${DSS_STARS_DAT_PATH}")
target_link_libraries(dss_catalog_tests PRIVATE dss_catalog_host dss_test_counting_new GTest::gtest_main
  dss_warnings)
gtest_discover_tests(dss_catalog_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_executable(dss_catalog_firmware_tests test_catalog_firmware.cpp)
target_compile_definitions(dss_catalog_firmware_tests PRIVATE
  DSS_FIRMWARE_CATALOG_BUDGET_BYTES=${DSS_FIRMWARE_CATALOG_BUDGET_BYTES})
target_link_libraries(dss_catalog_firmware_tests PRIVATE dss_catalog_firmware GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_catalog_firmware_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
