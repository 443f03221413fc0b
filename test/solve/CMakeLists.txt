# dss solve end to end, on logs synthesized by ERFA (test-only generator), and the host parsers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)

add_executable(dss_solve_tests
  body_log_generator.cpp
  erfa_log_generator.cpp
  test_config.cpp
  test_observation_log.cpp
  test_solve_end_to_end.cpp
  test_solve_pipeline.cpp
  test_handwritten_log.cpp
  test_solve_catalog.cpp
  catalog_candidates.cpp
  test_accuracy_defects.cpp
  test_solve_bodies.cpp)
target_include_directories(dss_solve_tests PRIVATE ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(dss_solve_tests PRIVATE dss_host dss_catalog_host PkgConfig::ERFA GTest::gtest_main dss_warnings)
target_compile_definitions(dss_solve_tests PRIVATE DSS_BINARY="$<TARGET_FILE:dss>"
  DSS_TEST_DATA="${PROJECT_SOURCE_DIR}/test/data")
add_dependencies(dss_solve_tests dss)
gtest_discover_tests(dss_solve_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The generator as a tool, for examples (README) and trying dss solve by hand.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(dss-erfa-loggen erfa_loggen_main.cpp erfa_log_generator.cpp)
target_link_libraries(dss-erfa-loggen PRIVATE dss_core PkgConfig::ERFA nlohmann_json::nlohmann_json
  CLI11::CLI11 dss_warnings)
