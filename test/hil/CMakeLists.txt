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

# `dss hil` acceptance runs: the firmware in QEMU fed by the emulators over a simulated site.
if(DSS_QEMU_SYSTEM_ARM AND EXISTS ${DSS_TEST_PYTHON} AND TARGET dss)
  add_test(NAME hil.nominal_in_qemu
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hil_test.py $<TARGET_FILE:dss> nominal)
  add_test(NAME hil.faults_in_qemu
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hil_test.py $<TARGET_FILE:dss> faults)
  add_test(NAME hil.mars_in_qemu
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hil_test.py $<TARGET_FILE:dss> mars)
  # QEMU on its instruction count, the emulators on its virtual clock (docs/hil.md): load
  # changes no outcome, so these need no RUN_SERIAL.
  set_tests_properties(hil.nominal_in_qemu hil.faults_in_qemu hil.mars_in_qemu PROPERTIES
    TIMEOUT 300 LABELS "firmware;hil" PASS_REGULAR_EXPRESSION "hil [a-z]+: passed")
  # That property itself: a run beside a spinning process per core gives the same validity, star
  # count and flags per fix; and a run recorded with --qemu-record replays byte for byte.
  add_test(NAME hil.qemu_outcome_ignores_load
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/qemu_clock_test.py $<TARGET_FILE:dss> load)
  add_test(NAME hil.qemu_record_replays_exactly
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/qemu_clock_test.py $<TARGET_FILE:dss> replay)
  set_tests_properties(hil.qemu_outcome_ignores_load hil.qemu_record_replays_exactly PROPERTIES
    LABELS "firmware;hil" PASS_REGULAR_EXPRESSION "qemu clock \\([a-z]+\\): passed")
  set_tests_properties(hil.qemu_outcome_ignores_load PROPERTIES TIMEOUT 120)
  # Record mode is the exception: QEMU 7.2 hands recorded chardev input to the UART only when
  # the vCPU next accounts time, so a starved recording runs for minutes (docs/faults.md). It
  # runs alone; replaying it is exact whatever the load.
  set_tests_properties(hil.qemu_record_replays_exactly PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
endif()

# The host build in lockstep with the emulators (docs/hil.md): a pure function of its seed, so
# these need no RUN_SERIAL; the lockstep test loads every core on purpose.
if(EXISTS ${DSS_TEST_PYTHON} AND TARGET dss AND TARGET dss-firmware-host)
  add_test(NAME hil.nominal_host_build
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hil_test.py $<TARGET_FILE:dss> nominal --host)
  add_test(NAME hil.mars_host_build
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hil_test.py $<TARGET_FILE:dss> mars --host)
  set_tests_properties(hil.nominal_host_build hil.mars_host_build PROPERTIES
    TIMEOUT 120 LABELS "firmware;hil" PASS_REGULAR_EXPRESSION "hil [a-z]+: passed")
  add_test(NAME hil.lockstep_is_deterministic
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_test.py $<TARGET_FILE:dss>)
  set_tests_properties(hil.lockstep_is_deterministic PROPERTIES
    TIMEOUT 120 LABELS "firmware;hil" PASS_REGULAR_EXPRESSION "lockstep: passed")
endif()

# The watchdog resets a hung firmware (the fault-hook test image, board option hang_at_s), which
# resumes fixes with its stored settings.
set(DSS_FIRMWARE_FAULTS_ELF "${PROJECT_SOURCE_DIR}/build/cortex-m7/bin/dss-firmware-faults.elf")
if(DSS_QEMU_SYSTEM_ARM AND EXISTS ${DSS_TEST_PYTHON} AND TARGET dss)
  add_test(NAME hil.watchdog_resets_a_hung_firmware
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/watchdog_test.py $<TARGET_FILE:dss>
            ${DSS_FIRMWARE_FAULTS_ELF} hang)
  add_test(NAME hil.stack_guard_stops_and_the_watchdog_resets
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/watchdog_test.py $<TARGET_FILE:dss>
            ${DSS_FIRMWARE_FAULTS_ELF} stack)
  add_test(NAME hil.failed_assert_safe_state_and_watchdog_reset
    COMMAND ${DSS_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/watchdog_test.py $<TARGET_FILE:dss>
            ${DSS_FIRMWARE_FAULTS_ELF} assert)
  set_tests_properties(hil.watchdog_resets_a_hung_firmware hil.stack_guard_stops_and_the_watchdog_resets
    hil.failed_assert_safe_state_and_watchdog_reset
    PROPERTIES TIMEOUT 180 LABELS "firmware;hil" PASS_REGULAR_EXPRESSION "watchdog test \\([a-z]+\\): passed")
endif()
