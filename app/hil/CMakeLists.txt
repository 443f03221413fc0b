# Host side of the hardware-in-the-loop runs: the real sky for the emulated tracker. Consumers
# link one star catalog (dss_catalog_host or dss_catalog_firmware) themselves.
add_library(dss_real_sky STATIC real_sky.cpp)
target_include_directories(dss_real_sky PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_real_sky PUBLIC dss_astro dss_core PRIVATE dss_warnings)

# The integrity test's rates over Monte Carlo frames with tracker faults (`dss montecarlo
# --figure integrity`); the consumer links the catalog, as for dss_real_sky.
add_library(dss_fault_montecarlo STATIC fault_montecarlo.cpp)
target_include_directories(dss_fault_montecarlo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dss_fault_montecarlo PUBLIC dss_real_sky dss_fix PRIVATE dss_warnings)
