# The frame protocol (app/protocol/PROTOCOL.md): COBS, CRC-32C, frames, messages, commands and
# the settings record. Firmware path: no heap, no exceptions, builds for the Cortex-M7 too.
add_library(dss_protocol STATIC
  calibration_cov_link.cpp
  cobs.cpp
  commands.cpp
  frame.cpp
  messages.cpp
  nmea.cpp
  nmea_format.cpp
  settings.cpp)
target_include_directories(dss_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_protocol PUBLIC dss_hal dss_defaults PRIVATE dss_core dss_warnings dss_firmware_codegen)

# The integrity and covariance settings into the fix pipeline's configuration (firmware and host share it); its
# own library so that the protocol codec itself does not depend on the fix pipeline.
add_library(dss_integrity_config STATIC integrity_config.cpp calibration_cov_config.cpp)
target_link_libraries(dss_integrity_config PUBLIC dss_protocol dss_fix PRIVATE dss_core dss_warnings dss_firmware_codegen)
