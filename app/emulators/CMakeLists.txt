# Sensor emulators (host): the real wire protocols over a pty or TCP socket, fed by a scene
# model, with fault injection. A library (reused by the HIL tests and `dss hil`) and one small
# executable per sensor.
add_library(dss_emulators STATIC scene.cpp faults.cpp st16_device.cpp tilt_device.cpp runner.cpp
  emulator_cli.cpp)
target_include_directories(dss_emulators PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(dss_emulators PUBLIC dss_core dss_sim dss_drivers dss_hal_posix CLI11::CLI11
  PRIVATE dss_warnings)

add_executable(dss-emu-st16 st16_emu_main.cpp)
target_link_libraries(dss-emu-st16 PRIVATE dss_emulators dss_warnings)
add_executable(dss-emu-tilt tilt_emu_main.cpp)
target_link_libraries(dss-emu-tilt PRIVATE dss_emulators dss_warnings)
