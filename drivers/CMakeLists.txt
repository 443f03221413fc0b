# Sensor drivers, written only against hal/ interfaces. Each is a pure byte-at-a-time parser
# (compiled here) plus a header-only polled adapter templated on the hal::SerialPort concept, so
# the backend is whatever port the target links (mcu, posix, libusb, fake). The request/retry
# cycle both adapters share is common/request_cycle.hpp.
add_library(dss_drivers STATIC
  st16rt/nsp_parser.cpp
  st16rt/st16rt_result.cpp
  tufftilt/d801_parser.cpp)
target_include_directories(dss_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dss_drivers PUBLIC dss_hal dss_assert PRIVATE dss_warnings dss_firmware_codegen)

if(DSS_TARGET_MCU)
  add_library(dss_drivers_mcu_check STATIC mcu_instantiation.cpp)
  target_link_libraries(dss_drivers_mcu_check PRIVATE dss_drivers dss_hal_mcu dss_warnings dss_firmware_codegen)
endif()
