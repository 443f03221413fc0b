find_package(CLI11 REQUIRED)

add_executable(dss
  dss_main.cpp
  cmd_decode.cpp
  cmd_demo.cpp
  cmd_montecarlo.cpp
  cmd_solve.cpp)
target_include_directories(dss PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss PRIVATE dss_host dss_host_catalog dss_astro_iau2000a dss_sim dss_sim_catalog
  CLI11::CLI11 dss_warnings)
