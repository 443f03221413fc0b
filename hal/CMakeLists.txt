# HAL: interfaces at the root, one backend per sibling folder, picked per target here (never by
# #ifdef inside drivers).
if(DSS_TARGET_MCU)
  add_library(dss_hal_mcu STATIC mcu/cmsdk_uart.cpp mcu/semihosting.cpp)
  target_include_directories(dss_hal_mcu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dss_hal_mcu PRIVATE dss_warnings dss_firmware_codegen)
endif()
