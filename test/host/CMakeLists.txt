add_executable(dss_host_tests test_frame_json.cpp)
target_link_libraries(dss_host_tests PRIVATE dss_host GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_host_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The host tools under hostile input (docs/host-inputs.md), run on the dss binary of this build.
if(TARGET dss)
  add_test(NAME host.hostile_inputs
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hostile_inputs.py $<TARGET_FILE:dss>)
  set_tests_properties(host.hostile_inputs PROPERTIES LABELS unit TIMEOUT 120)
endif()
if(TARGET dss)
  add_test(NAME host.outputs
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py $<TARGET_FILE:dss>)
  set_tests_properties(host.outputs PROPERTIES LABELS unit TIMEOUT 300)
endif()
# Not under the sanitizers: the check caps the address space (RLIMIT_AS), which leaves no room
# for ASan's shadow memory.
if(TARGET dss AND NOT DSS_SANITIZE)
  add_test(NAME host.limits
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_limits.py $<TARGET_FILE:dss>)
  set_tests_properties(host.limits PROPERTIES LABELS unit TIMEOUT 300)
endif()
if(TARGET dss)
  add_test(NAME host.input_fields_doc
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_fields_doc.py $<TARGET_FILE:dss>
            ${PROJECT_SOURCE_DIR}/docs/host-inputs.md)
  set_tests_properties(host.input_fields_doc PROPERTIES LABELS unit)
endif()
if(TARGET dss)
  add_test(NAME host.calibration_trust
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_calibration_trust.py $<TARGET_FILE:dss>)
  set_tests_properties(host.calibration_trust PROPERTIES LABELS unit TIMEOUT 300)
endif()
