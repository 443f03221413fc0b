# The allocation-free core (firmware path): fixed-size Eigen, no I/O, no heap, no exceptions.
add_library(dss_core STATIC
  core/checked_inverse.cpp
  core/covariance.cpp
  core/elevation_solver.cpp
  core/frames.cpp
  core/geodesy.cpp
  core/inclinometer_model.cpp
  core/metrics.cpp
  core/star_batch.cpp
)
target_include_directories(dss_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dss_core PUBLIC Eigen3::Eigen dss_eigen_config PRIVATE dss_warnings dss_firmware_codegen)

# Host-only simulation helpers (random scenes for tests, demos and Monte Carlo).
if(NOT DSS_TARGET_MCU)
  add_library(dss_sim STATIC sim/synthetic_frame.cpp)
  target_include_directories(dss_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dss_sim PUBLIC dss_core PRIVATE dss_warnings)
endif()
add_subdirectory(catalog)
