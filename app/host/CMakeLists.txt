# Host-side I/O shared by the tools: the file formats of DESIGN.md §4. Heap and exceptions allowed.
find_package(nlohmann_json 3 REQUIRED)
add_library(dss_host STATIC
  config.cpp
  fix_record.cpp
  frame_json.cpp
  observation_log.cpp
  solve_pipeline.cpp)
target_include_directories(dss_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_host PUBLIC dss_core dss_astro dss_protocol nlohmann_json::nlohmann_json
  PRIVATE dss_warnings)
