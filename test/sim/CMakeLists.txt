add_executable(dss_sim_tests test_montecarlo.cpp)
target_link_libraries(dss_sim_tests PRIVATE dss_sim dss_astro GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_executable(dss_sim_accuracy_tests test_covariance_accuracy.cpp)
target_link_libraries(dss_sim_accuracy_tests PRIVATE dss_sim_catalog GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_sim_accuracy_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow)

add_test(NAME cli_montecarlo
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_montecarlo_test.sh $<TARGET_FILE:dss> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_montecarlo PROPERTIES LABELS slow TIMEOUT 120)

add_executable(dss_sim_catalog_tests test_catalog_sky.cpp)
target_link_libraries(dss_sim_catalog_tests PRIVATE dss_sim_catalog GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_sim_catalog_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_executable(dss_sim_scene_tests test_scene_simulator.cpp)
target_link_libraries(dss_sim_scene_tests PRIVATE dss_sim_scene GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_sim_scene_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_executable(dss_sim_log_tests test_simulated_log.cpp)
target_link_libraries(dss_sim_log_tests PRIVATE dss_host_sim GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_sim_log_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_test(NAME cli_simulate
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_simulate_test.sh $<TARGET_FILE:dss>)
set_tests_properties(cli_simulate PROPERTIES LABELS unit TIMEOUT 120)
