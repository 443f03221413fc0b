# Spec conformance: checks written from the docs alone (docs/conventions.md, docs/file-formats.md, app/protocol/PROTOCOL.md, docs/sensors.md), without reading the
# implementation. Their own ERFA synthesiser (synth.py: eraAtco13, eraC2t06a and the §3
# conventions), their own frame builder (proto.py: COBS, CRC-32C from §5) and their own sensor
# emulators on ptys (tiltemu.py, st16emu.py from §6) feed the dss tool exactly as an outside check
# would. Each prints PASS/FAIL per check and exits non-zero on any FAIL.
set(DSS_PYTHON /usr/bin/python3)
foreach(check IN ITEMS check_solve check_decode check_sim check_calibrate)
  add_test(NAME spec.${check} COMMAND ${DSS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${check}.py)
  set_tests_properties(spec.${check} PROPERTIES LABELS slow TIMEOUT 300
    ENVIRONMENT "DSS=$<TARGET_FILE:dss>")
endforeach()
# The sensor checks wait out real idle timeouts on ptys: alone, so that load cannot starve them.
foreach(check IN ITEMS tilt_tests st16_tests)
  add_test(NAME spec.${check} COMMAND ${DSS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${check}.py)
  set_tests_properties(spec.${check} PROPERTIES LABELS slow TIMEOUT 600 RUN_SERIAL TRUE
    ENVIRONMENT "DSS=$<TARGET_FILE:dss>")
endforeach()
# The command link of the firmware's host build (SET_CALIBRATION_COV, GET_SETTINGS, settings_crc),
# spoken over TCP with proto.py's frames.
if(TARGET dss-firmware-host)
  add_test(NAME spec.check_firmware_commands
    COMMAND ${DSS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware_commands.py)
  set_tests_properties(spec.check_firmware_commands PROPERTIES LABELS slow TIMEOUT 300
    ENVIRONMENT "DSS_FIRMWARE_HOST=$<TARGET_FILE:dss-firmware-host>")
endif()
