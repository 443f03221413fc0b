# Two-slot, power-fail-safe settings store over hal::BlockStorage (header-only, firmware path).
add_library(dss_settings INTERFACE)
target_include_directories(dss_settings INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_settings INTERFACE dss_protocol dss_hal)
