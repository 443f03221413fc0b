# The dss tool's shared options (app/tools/shared_options.hpp): the parsers as a unit test, and
# every subcommand's --help compared option by option.
add_executable(dss_tools_tests test_shared_options.cpp)
target_link_libraries(dss_tools_tests PRIVATE dss_tools_options GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_tools_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_test(NAME cli.shared_options_agree
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_shared_options.py $<TARGET_FILE:dss>)
set_tests_properties(cli.shared_options_agree PROPERTIES LABELS unit TIMEOUT 60)
