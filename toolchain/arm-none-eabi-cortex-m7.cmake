# Bare-metal Cortex-M7 with the double-precision FPU (QEMU mps2-an500), newlib-nano.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy)
set(CMAKE_SIZE arm-none-eabi-size)
set(CMAKE_NM arm-none-eabi-nm)

set(DSS_MCU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
# -Wno-psabi: GCC notes an ABI change of GCC 7.1 for std::span arguments; we build everything
# with one compiler, so it cannot bite.
set(DSS_MCU_WARN "-Wno-psabi")
set(CMAKE_C_FLAGS_INIT "${DSS_MCU_FLAGS} -ffunction-sections -fdata-sections -fno-math-errno")
set(CMAKE_CXX_FLAGS_INIT "${DSS_MCU_FLAGS} ${DSS_MCU_WARN} -ffunction-sections -fdata-sections -fno-math-errno -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${DSS_MCU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${DSS_MCU_FLAGS} --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -Wl,--print-memory-usage")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Eigen is header-only and target independent: let find_package see the host's copy.
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
list(APPEND CMAKE_PREFIX_PATH /usr)
set(DSS_LINKER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/mps2-an500.ld)
