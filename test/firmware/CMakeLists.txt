# The cross-built firmware image run under QEMU (mps2-an500). scripts/test builds the
# cortex-m7 preset first; the test fails if the image is missing.
set(DSS_FIRMWARE_ELF "${PROJECT_SOURCE_DIR}/build/cortex-m7/bin/dss-firmware.elf" CACHE FILEPATH
    "Firmware image for the QEMU tests")
set(DSS_SELFTEST_ELF "${PROJECT_SOURCE_DIR}/build/cortex-m7/bin/dss-selftest.elf" CACHE FILEPATH
    "Core self-test image for the QEMU tests")
find_program(DSS_QEMU_SYSTEM_ARM qemu-system-arm)
if(DSS_QEMU_SYSTEM_ARM)
  add_test(NAME firmware.selftest_in_qemu
    COMMAND ${DSS_QEMU_SYSTEM_ARM} -M mps2-an500 -display none -monitor none
            -semihosting-config enable=on,target=native -serial stdio -kernel ${DSS_SELFTEST_ELF})
  set_tests_properties(firmware.selftest_in_qemu PROPERTIES TIMEOUT 60 LABELS "firmware"
    PASS_REGULAR_EXPRESSION "DSS selftest: .* err_prad=0 ")
  set(DSS_CATALOG_SELFTEST_ELF "${PROJECT_SOURCE_DIR}/build/cortex-m7/bin/dss-catalog-selftest.elf" CACHE
      FILEPATH "Catalog firmware image for the QEMU tests")
  add_test(NAME firmware.catalog_selftest_in_qemu
    COMMAND ${DSS_QEMU_SYSTEM_ARM} -M mps2-an500 -display none -monitor none
            -semihosting-config enable=on,target=native -serial stdio -kernel ${DSS_CATALOG_SELFTEST_ELF})
  set_tests_properties(firmware.catalog_selftest_in_qemu PROPERTIES TIMEOUT 60 LABELS "firmware"
    PASS_REGULAR_EXPRESSION "DSS catalog selftest: .* wrong=0 ok")
else()
  message(WARNING "qemu-system-arm not found: the firmware tests are not registered")
endif()
