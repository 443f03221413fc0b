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
target_link_libraries(dss_host PUBLIC dss_core dss_astro dss_fix dss_protocol nlohmann_json::nlohmann_json
  PRIVATE dss_warnings)
# The firmware path's source file names, for naming the file id of a failed DSS_ASSERT (FAULT,
# STATUS) in dss decode: configure-time list, refreshed when files come and go.
file(GLOB_RECURSE DSS_FIRMWARE_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/lib/*.hpp ${PROJECT_SOURCE_DIR}/lib/*.cpp
  ${PROJECT_SOURCE_DIR}/drivers/*.hpp ${PROJECT_SOURCE_DIR}/drivers/*.cpp
  ${PROJECT_SOURCE_DIR}/hal/*.hpp ${PROJECT_SOURCE_DIR}/hal/*.cpp
  ${PROJECT_SOURCE_DIR}/app/firmware/*.hpp ${PROJECT_SOURCE_DIR}/app/firmware/*.cpp
  ${PROJECT_SOURCE_DIR}/app/protocol/*.hpp ${PROJECT_SOURCE_DIR}/app/protocol/*.cpp
  ${PROJECT_SOURCE_DIR}/app/settings/*.hpp ${PROJECT_SOURCE_DIR}/app/settings/*.cpp)
set(DSS_SOURCE_NAMES_INC "")
foreach(f ${DSS_FIRMWARE_SOURCES})
  get_filename_component(n ${f} NAME)
  string(APPEND DSS_SOURCE_NAMES_INC "\"${n}\",\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/firmware_source_names.inc CONTENT "${DSS_SOURCE_NAMES_INC}")
target_include_directories(dss_host PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The built-in (host, V <= 9) catalog as the solve pipeline's star lookup. A target of its own so
# that dss_host does not decide which catalog variant its users link.
add_library(dss_host_catalog STATIC catalog_lookup.cpp)
target_link_libraries(dss_host_catalog PUBLIC dss_host dss_catalog_host PRIVATE dss_warnings)

# `dss simulate`'s writers (observation log lines and truth file of a simulated sextant).
add_library(dss_host_sim STATIC simulated_log.cpp)
target_link_libraries(dss_host_sim PUBLIC dss_host dss_sim_scene PRIVATE dss_warnings)
