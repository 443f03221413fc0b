# The superloop firmware (MCU and host builds), its protocol and settings, and the host tools.
add_subdirectory(protocol)
add_subdirectory(settings)

# The application core of the firmware (fix engine): firmware path, the same on every target.
add_library(dss_firmware_app STATIC firmware/assert_trap.cpp firmware/fix_engine.cpp)
target_include_directories(dss_firmware_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dss_firmware_app PUBLIC dss_core dss_astro dss_fix dss_catalog_firmware dss_drivers
  dss_protocol dss_settings PRIVATE dss_warnings dss_firmware_codegen)

if(DSS_TARGET_MCU)
  # One bare-metal image per entry point, each linked with the start-up and the linker script,
  # and each checked after the link: no allocator in the image (proof, not promise), sizes shown.
  function(dss_add_mcu_image name)
    add_executable(${name}.elf ${ARGN} ${PROJECT_SOURCE_DIR}/toolchain/startup_mps2_an500.c)
    target_link_libraries(${name}.elf PRIVATE dss_hal_mcu dss_warnings dss_firmware_codegen)
    target_link_options(${name}.elf PRIVATE -T${DSS_LINKER_SCRIPT}
      -Wl,-Map=${CMAKE_BINARY_DIR}/bin/${name}.map)
    add_custom_command(TARGET ${name}.elf POST_BUILD
      COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DSIZE=${CMAKE_SIZE} -DELF=$<TARGET_FILE:${name}.elf>
              -P ${PROJECT_SOURCE_DIR}/toolchain/check_no_heap.cmake
      VERBATIM)
  endfunction()

  # The superloop firmware.
  dss_add_mcu_image(dss-firmware firmware/main_mcu.cpp)
  target_link_libraries(dss-firmware.elf PRIVATE dss_firmware_app)
  # The same firmware with its test-only fault hooks (board option hang_at_s): never flown.
  dss_add_mcu_image(dss-firmware-faults firmware/main_mcu.cpp)
  target_link_libraries(dss-firmware-faults.elf PRIVATE dss_firmware_app)
  target_compile_definitions(dss-firmware-faults.elf PRIVATE DSS_FAULT_HOOKS=1)
  # Replay build: solves a recorded frame (read through semihosting) for the instruction count.
  dss_add_mcu_image(dss-replay firmware/replay_main.cpp)
  target_link_libraries(dss-replay.elf PRIVATE dss_firmware_app)
  # The core's self-test (one noise-free frame at a known site).
  dss_add_mcu_image(dss-selftest firmware/selftest_main.cpp)
  target_link_libraries(dss-selftest.elf PRIVATE dss_core)
  # The on-board star catalog on the target: lookup and identification under QEMU, and the
  # image's size with the table (the catalog's real flash cost).
  dss_add_mcu_image(dss-catalog-selftest firmware/catalog_selftest_main.cpp)
  target_link_libraries(dss-catalog-selftest.elf PRIVATE dss_catalog_firmware)
else()
  find_package(CLI11 REQUIRED)
  # The same superloop on a Linux host against the POSIX HAL (bench and rover use).
  add_executable(dss-firmware-host firmware/main_host.cpp)
  target_link_libraries(dss-firmware-host PRIVATE dss_firmware_app dss_hal_posix dss_warnings)
  add_subdirectory(host)
  add_subdirectory(hil)
  if(DSS_HOST_TOOLS)
    add_subdirectory(gravity)
    add_subdirectory(calib)
    add_subdirectory(emulators)
    add_subdirectory(tools)
  endif()
endif()
