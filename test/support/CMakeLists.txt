# Shared test support linked into test executables (not a test executable itself).
add_library(dss_test_counting_new OBJECT counting_new.cpp)
target_include_directories(dss_test_counting_new PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dss_test_counting_new PRIVATE dss_warnings)
