# The superloop firmware (MCU) and the host tools.
add_subdirectory(protocol)
if(DSS_TARGET_MCU)
  add_executable(dss-firmware.elf
    firmware/selftest_main.cpp
    ${PROJECT_SOURCE_DIR}/toolchain/startup_mps2_an500.c)
  target_link_libraries(dss-firmware.elf PRIVATE dss_core dss_hal_mcu dss_warnings dss_firmware_codegen)
  target_link_options(dss-firmware.elf PRIVATE -T${DSS_LINKER_SCRIPT}
    -Wl,-Map=${CMAKE_BINARY_DIR}/bin/dss-firmware.map)
  # Proof, not promise: the image must not link an allocator. The check runs on every build.
  add_custom_command(TARGET dss-firmware.elf POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DSIZE=${CMAKE_SIZE} -DELF=$<TARGET_FILE:dss-firmware.elf>
            -P ${PROJECT_SOURCE_DIR}/toolchain/check_no_heap.cmake
    VERBATIM)

  # The on-board star catalog on the target: lookup and identification under QEMU, the same
  # no-heap check, and the image's size with the table (the catalog's real flash cost).
  add_executable(dss-catalog-selftest.elf
    firmware/catalog_selftest_main.cpp
    ${PROJECT_SOURCE_DIR}/toolchain/startup_mps2_an500.c)
  target_link_libraries(dss-catalog-selftest.elf PRIVATE dss_catalog_firmware dss_hal_mcu dss_warnings
    dss_firmware_codegen)
  target_link_options(dss-catalog-selftest.elf PRIVATE -T${DSS_LINKER_SCRIPT}
    -Wl,-Map=${CMAKE_BINARY_DIR}/bin/dss-catalog-selftest.map)
  add_custom_command(TARGET dss-catalog-selftest.elf POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DSIZE=${CMAKE_SIZE} -DELF=$<TARGET_FILE:dss-catalog-selftest.elf>
            -P ${PROJECT_SOURCE_DIR}/toolchain/check_no_heap.cmake
    VERBATIM)
else()
  add_subdirectory(host)
  if(DSS_HOST_TOOLS)
    add_subdirectory(calib)
    add_subdirectory(tools)
  endif()
endif()
