# Gravity fields and the deflection of the vertical (app/gravity, docs/gravity.md): the parser,
# the geometry against closed forms, and the models against published figures.
add_executable(dss_gravity_tests test_sha_model.cpp test_deflection_geometry.cpp test_published_figures.cpp)
target_link_libraries(dss_gravity_tests PRIVATE dss_gravity GTest::gtest_main dss_warnings)
gtest_discover_tests(dss_gravity_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The EGM96 slope against an independent reading of the same grid (numpy + a scipy spline), and
# the model deflection through dss simulate and dss solve.
add_test(NAME gravity.earth_slope_independent
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_earth_slope.py $<TARGET_FILE:dss> ${DSS_GEOID_GRID})
set_tests_properties(gravity.earth_slope_independent PROPERTIES LABELS unit TIMEOUT 60)
add_test(NAME gravity.solve_with_model
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_solve_with_model.py $<TARGET_FILE:dss>
          ${CMAKE_CURRENT_BINARY_DIR}/solve_with_model)
set_tests_properties(gravity.solve_with_model PROPERTIES LABELS unit TIMEOUT 60)
