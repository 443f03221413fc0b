
# What `dss hil` and `dss decode` print live (table or JSON lines), the truth, the plot, the
# followed stream: a library so the table renderer is unit-tested (test/tools).
add_library(dss_tools_live STATIC fix_table.cpp fix_truth.cpp fix_plot.cpp interrupt.cpp live_output.cpp
  stream_reader.cpp)
target_include_directories(dss_tools_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_tools_live PUBLIC dss_host PRIVATE dss_warnings)
target_compile_definitions(dss_tools_live PRIVATE
  DSS_PLOT_FIXES_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot-fixes")

# The options the subcommands share (shared_options.hpp), a library so that tests check it too.
add_library(dss_tools_options STATIC shared_options.cpp body_options.cpp)
target_include_directories(dss_tools_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_tools_options PUBLIC dss_host dss_protocol CLI11::CLI11 PRIVATE dss_warnings)

add_executable(dss
  dss_main.cpp
  cmd_calibrate.cpp
  calibrate_site.cpp
  cmd_decode.cpp
  cmd_deflection.cpp
  command_link.cpp
  deflection_source.cpp
  deflection_upload.cpp
  cmd_demo.cpp
  cmd_hil.cpp
  hil_lockstep.cpp
  cmd_input_fields.cpp
  cmd_montecarlo.cpp
  montecarlo_integrity.cpp
  cmd_probe.cpp
  cmd_record_frame.cpp
  cmd_simulate.cpp
  cmd_solve.cpp
  cmd_upload_calibration.cpp
  output_file.cpp
  port_spec.cpp)
target_include_directories(dss PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss PRIVATE dss_gravity dss_tools_live dss_tools_options dss_host dss_calib dss_host_catalog dss_host_sim dss_astro_iau2000a dss_sim
  dss_sim_catalog dss_real_sky dss_fault_montecarlo
  dss_drivers dss_protocol dss_hal_posix dss_hal_libusb dss_emulators CLI11::CLI11 dss_warnings)
# The tracker emulated by the host tools reports stars the firmware's catalog holds.
target_compile_definitions(dss PRIVATE DSS_FIRMWARE_CATALOG_VMAX=${DSS_FIRMWARE_CATALOG_VMAX})
