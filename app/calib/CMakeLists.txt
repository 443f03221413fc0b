# Host-only calibration (paper §3-4): the residual model, the fit (Ceres), its covariance and
# observability, and the JSON/report output. Heap and exceptions allowed.
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(dss_calib STATIC
  calibrate.cpp
  campaign_from_log.cpp
  campaign_json.cpp
  parameters.cpp
  report.cpp
  result_json.cpp)
target_include_directories(dss_calib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_calib PUBLIC dss_core dss_host dss_astro dss_catalog_host Ceres::ceres nlohmann_json::nlohmann_json PRIVATE dss_warnings)
