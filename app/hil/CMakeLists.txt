# Host side of the hardware-in-the-loop runs: the real sky for the emulated tracker. Consumers
# link one star catalog (dss_catalog_host or dss_catalog_firmware) themselves.
add_library(dss_real_sky STATIC real_sky.cpp)
target_include_directories(dss_real_sky PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_real_sky PUBLIC dss_astro dss_core PRIVATE dss_warnings)
