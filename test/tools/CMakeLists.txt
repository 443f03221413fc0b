# What dss hil and dss decode show: the table renderer (unit tests), the terminal and pipe
# behaviour of the tools, and the plot script.
add_executable(dss_tools_tests test_fix_table.cpp test_shared_options.cpp test_paced_port.cpp)
target_link_libraries(dss_tools_tests PRIVATE dss_tools_live dss_tools_options GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_tools_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

set(DSS_TEST_PYTHON /usr/bin/python3)
if(EXISTS ${DSS_TEST_PYTHON} AND TARGET dss AND TARGET dss-firmware-host)
  # The host build of the firmware in the loop, in lockstep (docs/hil.md): load changes nothing.
  add_test(NAME tools.live_table_hil
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/live_output_test.py $<TARGET_FILE:dss> hil)
  set_tests_properties(tools.live_table_hil PROPERTIES
    TIMEOUT 300 LABELS "hil" PASS_REGULAR_EXPRESSION "live output [a-z]+: passed")
  # dss decode --follow against a file written on a wall-clock schedule: alone.
  add_test(NAME tools.decode_follow
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/live_output_test.py $<TARGET_FILE:dss> follow)
  set_tests_properties(tools.decode_follow PROPERTIES
    TIMEOUT 300 LABELS "hil" PASS_REGULAR_EXPRESSION "live output [a-z]+: passed" RUN_SERIAL TRUE)
endif()
if(EXISTS ${DSS_TEST_PYTHON})
  # The fixture: the first 3 non-fix lines and the first 8 fix lines printed by
  # `dss hil --host --frames 30 --seed 3 --truth hil_truth.json`.
  add_test(NAME tools.plot_fixes
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/plot_fixes_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/plot)
  set_tests_properties(tools.plot_fixes PROPERTIES TIMEOUT 120 LABELS "tools"
    PASS_REGULAR_EXPRESSION "plot-fixes: passed")
endif()
# The dss tool's shared options (app/tools/shared_options.hpp): every subcommand's --help
# compared option by option (the parsers' unit tests, SharedOptions.*, are in dss_tools_tests).
add_test(NAME cli.shared_options_agree
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_shared_options.py $<TARGET_FILE:dss>)
set_tests_properties(cli.shared_options_agree PROPERTIES LABELS unit TIMEOUT 60)
