# Host-only calibration (paper §3-4): the residual model, the fit (Ceres), its covariance and
# observability, and the JSON/report output. Heap and exceptions allowed.
find_package(Ceres REQUIRED)
add_library(dss_calib STATIC
  calibrate.cpp
  parameters.cpp)
target_include_directories(dss_calib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_calib PUBLIC dss_core Ceres::ceres PRIVATE dss_warnings)
