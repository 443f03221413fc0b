# Linux avionics board (aarch64, glibc) with Debian's cross compiler. Tests run on the build
# machine through qemu-aarch64-static (CMAKE_CROSSCOMPILING_EMULATOR), which ctest and
# gtest_discover_tests use for every target executable.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_ASM_COMPILER aarch64-linux-gnu-gcc)

set(DSS_AARCH64_SYSROOT /usr/aarch64-linux-gnu)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static -L ${DSS_AARCH64_SYSROOT})

set(CMAKE_FIND_ROOT_PATH ${DSS_AARCH64_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Header-only packages (Eigen, nlohmann_json, CLI11) are architecture independent: let
# find_package see the build machine's copies. Compiled libraries stay target-only (above).
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
list(APPEND CMAKE_PREFIX_PATH /usr)
