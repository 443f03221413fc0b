# Integrity and the one pipeline: the firmware's engine (firmware catalog) against `dss solve`.
if(DSS_HOST_TOOLS)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(dss_integrity_tests test_one_pipeline.cpp)
  target_compile_definitions(dss_integrity_tests PRIVATE DSS_BINARY="$<TARGET_FILE:dss>")
  target_link_libraries(dss_integrity_tests PRIVATE dss_firmware_app dss_real_sky
    nlohmann_json::nlohmann_json GTest::gtest_main dss_warnings)
  add_dependencies(dss_integrity_tests dss)
  gtest_discover_tests(dss_integrity_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()

# The emulated tracker's misidentification fault through the firmware's fix engine, and the
# integrity Monte Carlo of `dss montecarlo --figure integrity`.
if(DSS_HOST_TOOLS)
  add_executable(dss_integrity_tracker_tests test_misidentified_tracker.cpp test_fault_montecarlo.cpp)
  target_link_libraries(dss_integrity_tracker_tests PRIVATE dss_firmware_app dss_emulators dss_real_sky dss_fault_montecarlo
    GTest::gtest_main dss_warnings)
  gtest_discover_tests(dss_integrity_tracker_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()
