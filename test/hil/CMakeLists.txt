# Firmware-in-the-loop tests: the firmware image in QEMU (scripts/test builds the cortex-m7 preset
# first). Labelled "firmware" so the sanitizer pass skips them.
find_program(DSS_QEMU_SYSTEM_ARM qemu-system-arm)
set(DSS_TEST_PYTHON /usr/bin/python3)
if(DSS_QEMU_SYSTEM_ARM AND EXISTS ${DSS_TEST_PYTHON})
  add_test(NAME hil.power_cut_during_settings_write
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/power_cut_test.py ${DSS_FIRMWARE_ELF})
  set_tests_properties(hil.power_cut_during_settings_write PROPERTIES TIMEOUT 120
    LABELS "firmware;hil" PASS_REGULAR_EXPRESSION "nothing lost")
endif()
