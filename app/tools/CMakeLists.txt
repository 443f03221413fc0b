
add_executable(dss
  dss_main.cpp
  cmd_decode.cpp
  cmd_demo.cpp
  cmd_montecarlo.cpp
  cmd_probe.cpp
  cmd_solve.cpp
  port_spec.cpp)
target_include_directories(dss PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss PRIVATE dss_host dss_astro_iau2000a dss_sim dss_sim_catalog dss_drivers
  dss_hal_posix dss_hal_libusb CLI11::CLI11
  dss_warnings)
