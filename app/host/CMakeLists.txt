# Host-side I/O shared by the tools: the file formats of docs/file-formats.md. Heap and exceptions allowed.
find_package(nlohmann_json 3 REQUIRED)
add_library(dss_host STATIC
  calibration_settings.cpp
  config.cpp
  fix_record.cpp
  frame_json.cpp
  input_fields.cpp
  leap_seconds_file.cpp
  observation_log.cpp
  solve_pipeline.cpp
  validated_json.cpp)
target_include_directories(dss_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_host PUBLIC dss_core dss_astro dss_fix dss_protocol dss_integrity_config nlohmann_json::nlohmann_json
  PRIVATE dss_warnings)

# The built-in (host, V <= 9) catalog as the solve pipeline's star lookup. A target of its own so
# that dss_host does not decide which catalog variant its users link.
add_library(dss_host_catalog STATIC catalog_lookup.cpp)
target_link_libraries(dss_host_catalog PUBLIC dss_host dss_catalog_host PRIVATE dss_warnings)

# `dss simulate`'s writers (observation log lines and truth file of a simulated sextant).
add_library(dss_host_sim STATIC simulated_log.cpp)
target_link_libraries(dss_host_sim PUBLIC dss_host dss_sim_scene PRIVATE dss_warnings)
