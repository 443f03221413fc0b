add_library(dss_calib_testing STATIC synthetic_campaign.cpp synthetic_log.cpp)
target_include_directories(dss_calib_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dss_calib_testing PUBLIC dss_calib dss_sim dss_astro PRIVATE dss_warnings)

add_executable(dss_calib_tests
  test_residual_model.cpp
  test_parameters.cpp
  test_calibrate.cpp
  test_result_json.cpp
  test_campaign_bodies.cpp)
target_link_libraries(dss_calib_tests PRIVATE dss_calib_testing dss_astro GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_calib_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Monte Carlo over repeated campaigns: seconds, so it runs in the Release pass only.
add_executable(dss_calib_mc_tests test_calibrate_monte_carlo.cpp)
target_link_libraries(dss_calib_mc_tests PRIVATE dss_calib_testing GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_calib_mc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow)

# The scipy peer of the fit (same optimum within 0.1 % of the cost) and the Figure 6 plot,
# both on a synthetic campaign written by a helper.
add_executable(dss_calib_synth calib_synth_tool.cpp)
target_link_libraries(dss_calib_synth PRIVATE dss_calib_testing dss_warnings)
add_test(NAME calib.peer_scipy
  COMMAND sh -c "$<TARGET_FILE:dss_calib_synth> --frames 10 \"$0/peer_campaign.json\" \"$0/peer_result.json\" && /usr/bin/python3 \"$1/scripts/peer-calibrate-scipy\" \"$0/peer_campaign.json\" --result \"$0/peer_result.json\""
          ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(calib.peer_scipy PROPERTIES LABELS slow TIMEOUT 120)
add_test(NAME calib.plot_observability
  COMMAND sh -c "$<TARGET_FILE:dss_calib_synth> --articulate --frames 10 \"$0/art_campaign.json\" \"$0/art_result.json\" && /usr/bin/python3 \"$1/scripts/plot-observability\" \"$0/art_result.json\" -o \"$0/art_vt.png\" && test -s \"$0/art_vt.png\""
          ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(calib.plot_observability PROPERTIES LABELS slow TIMEOUT 120)

# Fixes made with a fitted calibration: sigma_geo with the calibration term against their
# scatter over campaigns (docs/calibration.md, "Calibration uncertainty in fixes").
add_library(dss_calcov_study_lib STATIC calibration_cov_study.cpp)
target_link_libraries(dss_calcov_study_lib PUBLIC dss_calib_testing dss_fix dss_sim_scene PRIVATE dss_warnings)
add_executable(dss_calcov_study calibration_cov_study_main.cpp)
target_link_libraries(dss_calcov_study PRIVATE dss_calcov_study_lib dss_warnings)
add_executable(dss_calcov_tests test_calibration_cov.cpp)
target_link_libraries(dss_calcov_tests PRIVATE dss_calcov_study_lib GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_calcov_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
add_test(NAME calib.calcov_ratio COMMAND dss_calcov_study --campaigns 100 --frames 2 --check)
set_tests_properties(calib.calcov_ratio PROPERTIES LABELS slow TIMEOUT 120)

# Table 5 on simulated campaigns (unmodelled inclinometer non-linearity, hold-out judged).
add_executable(dss_calib_table5 table5_experiment.cpp)
target_link_libraries(dss_calib_table5 PRIVATE dss_calib_testing dss_warnings)
add_test(NAME calib.table5_shape COMMAND dss_calib_table5 --trials 3 --frames 10 --check)
set_tests_properties(calib.table5_shape PROPERTIES LABELS slow TIMEOUT 300)

# dss calibrate end to end on synthetic observation logs (strapdown and articulate).
add_test(NAME calib.cli_calibrate
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_calibrate_test.sh $<TARGET_FILE:dss>
          $<TARGET_FILE:dss_calib_synth> ${PROJECT_SOURCE_DIR})
set_tests_properties(calib.cli_calibrate PROPERTIES LABELS slow TIMEOUT 300)

# dss upload-calibration against the firmware's host build over its TCP command link.
if(TARGET dss-firmware-host)
  add_test(NAME calib.cli_upload
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_upload_test.sh $<TARGET_FILE:dss>
            $<TARGET_FILE:dss-firmware-host> $<TARGET_FILE:dss_calib_synth>)
  set_tests_properties(calib.cli_upload PROPERTIES LABELS slow TIMEOUT 120)
endif()

# Campaign checks on dss simulate logs (strapdown and articulate, quick sizes).
add_test(NAME calib.simulate_campaigns
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_simulate_campaign_test.sh $<TARGET_FILE:dss>)
set_tests_properties(calib.simulate_campaigns PROPERTIES LABELS slow TIMEOUT 300)

# dss calibrate on Mars and the Moon without a known site: the free-site fit's fixes at new
# orientations agree with each other as well as a known-site calibration's (about 2 s).
add_test(NAME calib.free_site_bodies
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/free-site-bodies --check --dss $<TARGET_FILE:dss>)
set_tests_properties(calib.free_site_bodies PROPERTIES LABELS slow TIMEOUT 60)
