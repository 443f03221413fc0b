# The firmware's NMEA 0183 output decoded by a real gpsd (gpsfake, its own instance on a free
# port): QEMU firmware (needs the cortex-m7 image) and the host build. Labelled "firmware" so the
# sanitizer pass skips them; QEMU runs on its instruction count (docs/hil.md): no RUN_SERIAL.
find_program(DSS_QEMU_SYSTEM_ARM qemu-system-arm)
find_program(DSS_GPSFAKE gpsfake)
set(DSS_TEST_PYTHON /usr/bin/python3)
if(DSS_GPSFAKE AND EXISTS ${DSS_TEST_PYTHON} AND TARGET dss)
  if(DSS_QEMU_SYSTEM_ARM)
    add_test(NAME nmea.gpsd_decodes_qemu_firmware
      COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/gpsd_test.py $<TARGET_FILE:dss>)
    set_tests_properties(nmea.gpsd_decodes_qemu_firmware PROPERTIES TIMEOUT 400
      LABELS "firmware;hil;nmea" PASS_REGULAR_EXPRESSION "nmea qemu: passed")
  endif()
  add_test(NAME nmea.gpsd_decodes_host_build
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/gpsd_test.py $<TARGET_FILE:dss> --host)
  set_tests_properties(nmea.gpsd_decodes_host_build PROPERTIES TIMEOUT 300
    LABELS "firmware;hil;nmea" PASS_REGULAR_EXPRESSION "nmea host: passed")  # lockstep: no RUN_SERIAL
endif()

# The superloop's NMEA path with the emulated sensors on in-memory ports.
if(TARGET dss_emulators)
  add_executable(dss_nmea_tests test_superloop_nmea.cpp)
  target_link_libraries(dss_nmea_tests PRIVATE dss_firmware_app dss_emulators dss_real_sky
    dss_catalog_firmware dss_hal_fake GTest::gtest_main dss_warnings)
  gtest_discover_tests(dss_nmea_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()
