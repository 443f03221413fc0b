# HAL: interfaces at the root (header-only, `#include "hal/serial_port.hpp"`), one backend per
# sibling folder, picked per target here (never by #ifdef inside drivers).
add_library(dss_hal INTERFACE)
target_include_directories(dss_hal INTERFACE ${PROJECT_SOURCE_DIR})

if(DSS_TARGET_MCU)
  add_library(dss_hal_mcu STATIC mcu/cmsdk_uart.cpp mcu/semihosting.cpp mcu/semihosting_block_storage.cpp
    mcu/cmsdk_timer_clock.cpp mcu/cmsdk_watchdog.cpp)
  target_include_directories(dss_hal_mcu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dss_hal_mcu PUBLIC dss_hal PRIVATE dss_warnings dss_firmware_codegen)
else()
  # In-memory scriptable backend for unit tests (host only).
  add_library(dss_hal_fake STATIC fake/fake_serial_port.cpp fake/fake_block_storage.cpp)
  target_link_libraries(dss_hal_fake PUBLIC dss_hal PRIVATE dss_warnings)
  # termios ttys, pseudo-terminals, TCP sockets, monotonic clock (host only).
  add_library(dss_hal_posix STATIC posix/fd_port.cpp posix/tty_port.cpp posix/pty_pair.cpp posix/tcp_port.cpp
    posix/file_block_storage.cpp posix/lockstep.cpp)
  target_link_libraries(dss_hal_posix PUBLIC dss_hal PRIVATE dss_warnings)
  # USB-serial bridges claimed directly (host only).
  add_subdirectory(libusb)
endif()
