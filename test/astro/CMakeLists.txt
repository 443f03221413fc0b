# Astronomy tests: checked against ERFA (linked here only, never by the library).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)

add_executable(dss_astro_tests
  test_time_scales.cpp
  test_earth_orientation.cpp
  test_apparent_place.cpp
  test_refraction.cpp
  test_bodies.cpp
  test_no_heap.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(dss_astro_tests PRIVATE dss_astro dss_astro_iau2000a dss_fix PkgConfig::ERFA
  nlohmann_json::nlohmann_json dss_test_counting_new GTest::gtest_main dss_warnings)
target_compile_definitions(dss_astro_tests PRIVATE DSS_TEST_DATA="${PROJECT_SOURCE_DIR}/test/data")
gtest_discover_tests(dss_astro_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
