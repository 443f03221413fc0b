
add_executable(dss
  dss_main.cpp
  cmd_demo.cpp)
target_include_directories(dss PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss PRIVATE dss_host dss_sim CLI11::CLI11 dss_warnings)
