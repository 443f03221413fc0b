# The defaults every layer shares (noise, site, epoch, seed): one constexpr header, no code; the
# protocol's settings include it without linking the core.
add_library(dss_defaults INTERFACE)
target_include_directories(dss_defaults INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# DSS_ASSERT (core/dss_assert.hpp): the firmware path's invariant checks, on in every build.
add_library(dss_assert STATIC core/dss_assert.cpp)
target_include_directories(dss_assert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dss_assert PRIVATE dss_warnings dss_firmware_codegen)

# The allocation-free core (firmware path): fixed-size Eigen, no I/O, no heap, no exceptions.
add_library(dss_core STATIC
  core/calibration_covariance.cpp
  core/checked_inverse.cpp
  core/chi_square.cpp
  core/covariance.cpp
  core/elevation_solver.cpp
  core/frames.cpp
  core/geodesy.cpp
  core/inclinometer_model.cpp
  core/metrics.cpp
  core/star_batch.cpp
)
target_include_directories(dss_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dss_core PUBLIC dss_assert dss_defaults Eigen3::Eigen dss_eigen_config PRIVATE dss_warnings dss_firmware_codegen)

# Host-only simulation helpers (random scenes for tests, demos and Monte Carlo).
if(NOT DSS_TARGET_MCU)
  add_library(dss_sim STATIC
    sim/inclinometer_inverse.cpp
    sim/montecarlo.cpp
    sim/orientation_plan.cpp
    sim/performance_map.cpp
    sim/pinhole_camera.cpp
    sim/sky_source.cpp
    sim/synthetic_frame.cpp)
  target_include_directories(dss_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  find_package(Threads REQUIRED)
  target_link_libraries(dss_sim PUBLIC dss_core Threads::Threads PRIVATE dss_warnings)
endif()
add_subdirectory(catalog)

# The star catalog as a Monte Carlo sky source (a target of its own, so that dss_sim does not
# decide which catalog variant its users link).
if(NOT DSS_TARGET_MCU)
  add_library(dss_sim_catalog STATIC sim/catalog_sky.cpp)
  target_link_libraries(dss_sim_catalog PUBLIC dss_sim dss_catalog_host PRIVATE dss_warnings)
endif()

# Astronomy (firmware path): time scales, the bodies (Earth, Mars, Moon), Earth orientation (IAU 2006/2000B), a compact Earth
# ephemeris, apparent places and refraction.
add_library(dss_astro STATIC
  astro/apparent_place.cpp
  astro/body.cpp
  astro/body_earth.cpp
  astro/body_mars.cpp
  astro/body_moon.cpp
  astro/mars_time.cpp
  astro/earth_ephemeris.cpp
  astro/earth_orientation.cpp
  astro/fundamental_arguments.cpp
  astro/leap_seconds_list.cpp
  astro/nutation_2000b.cpp
  astro/refraction.cpp
  astro/time_scales.cpp
)
target_include_directories(dss_astro PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dss_astro PUBLIC dss_core PRIVATE dss_warnings dss_firmware_codegen)

# IAU 2000A nutation (1365 terms, ~50 KB of tables): host only, kept out of the firmware.
if(NOT DSS_TARGET_MCU)
  add_library(dss_astro_iau2000a STATIC astro/nutation_2000a.cpp)
  target_link_libraries(dss_astro_iau2000a PUBLIC dss_astro PRIVATE dss_warnings dss_firmware_codegen)
endif()

# The sextant's forward model for simulated observation logs: catalog + astronomy + sensors.
if(NOT DSS_TARGET_MCU)
  add_library(dss_sim_scene STATIC sim/scene_simulator.cpp)
  target_link_libraries(dss_sim_scene PUBLIC dss_sim_catalog dss_astro PRIVATE dss_warnings)
endif()

# The fix pipeline (firmware path, shared by the firmware and the host tools): calibration,
# astronomy, the frame checks and integrity test, pooled sums, solve, covariance, protection level.
add_library(dss_fix STATIC
  fix/fix_pipeline.cpp
  fix/integrity.cpp
)
target_include_directories(dss_fix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dss_fix PUBLIC dss_core dss_astro PRIVATE dss_warnings dss_firmware_codegen)
