cmake_minimum_required(VERSION 3.25)
project(DSS VERSION 0.1.0 LANGUAGES C CXX ASM)

# One source tree, two kinds of target: the host (tests, tools, HIL) and the bare-metal
# Cortex-M7 firmware. The toolchain file decides which; CMAKE_CROSSCOMPILING tells us here.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(DSS_BUILD_TESTS "Build the unit tests, benchmarks and host tools" ON)
option(DSS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Host tools and benchmarks need the build machine's libraries; a cross build of the unit tests
# (aarch64-linux preset) turns them off, and builds GoogleTest from Debian's sources for the target.
option(DSS_HOST_TOOLS "Build the host tools and benchmarks" ON)
option(DSS_GTEST_FROM_SOURCE "Build GoogleTest from /usr/src/googletest for the target" OFF)
option(DSS_FUZZ "Build the libFuzzer targets (clang; the `fuzz` preset)" OFF)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(DSS_TARGET_MCU ON)
else()
  set(DSS_TARGET_MCU OFF)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Warnings are errors in the project's own code only (dss_warnings is linked by our targets).
add_library(dss_warnings INTERFACE)
target_compile_options(dss_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wdouble-promotion
  -Wnull-dereference -Werror)

# Code generation for every firmware-path translation unit, on every target (linked PRIVATE):
# no exceptions, no RTTI, no errno from libm (so sqrt stays one instruction).
add_library(dss_firmware_codegen INTERFACE)
target_compile_options(dss_firmware_codegen INTERFACE -fno-math-errno
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)

# Eigen configuration shared by everything that includes the core (linked PUBLIC, so every TU
# sees the same Eigen). On the host EIGEN_RUNTIME_NO_MALLOC lets tests forbid allocation at run
# time inside the library itself; on the MCU EIGEN_NO_MALLOC makes any allocation a build error.
add_library(dss_eigen_config INTERFACE)
target_compile_definitions(dss_eigen_config INTERFACE EIGEN_MPL2_ONLY
  $<IF:$<BOOL:${DSS_TARGET_MCU}>,EIGEN_NO_MALLOC;EIGEN_NO_DEBUG,EIGEN_RUNTIME_NO_MALLOC>)

if(DSS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(DSS_FUZZ)
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(lib)
add_subdirectory(hal)
add_subdirectory(drivers)
add_subdirectory(app)

if(DSS_FUZZ)
  add_subdirectory(test/fuzz)
endif()

if(NOT DSS_TARGET_MCU AND DSS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
