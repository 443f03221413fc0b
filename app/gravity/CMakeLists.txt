# Gravity fields and the deflection of the vertical (host only, docs/gravity.md). The shipped
# fields (data/gravity) are unpacked into the build tree at configure time; the EGM96 geoid grid
# comes from Debian's proj-data.
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/SphericalHarmonic.hpp REQUIRED)
find_library(GEOGRAPHICLIB_LIBRARY GeographicLib REQUIRED)

set(DSS_GRAVITY_ARCHIVE ${PROJECT_SOURCE_DIR}/data/gravity/gravity-fields.tar.xz)
set(DSS_GRAVITY_DIR ${CMAKE_BINARY_DIR}/data/gravity)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DSS_GRAVITY_ARCHIVE})
file(ARCHIVE_EXTRACT INPUT ${DSS_GRAVITY_ARCHIVE} DESTINATION ${DSS_GRAVITY_DIR})
set(DSS_GEOID_GRID /usr/share/proj/egm96_15.gtx CACHE FILEPATH "EGM96 15' geoid grid (.gtx, proj-data)")

add_library(dss_gravity STATIC
  deflection_grid.cpp
  deflection_model.cpp
  field_deflection.cpp
  field_uncertainty.cpp
  geoid_grid.cpp
  harmonic_gravity.cpp
  sha_model.cpp
  vertical_deflection.cpp)
target_include_directories(dss_gravity PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(dss_gravity SYSTEM PUBLIC ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(dss_gravity PUBLIC dss_core dss_astro ${GEOGRAPHICLIB_LIBRARY} PRIVATE dss_warnings)
target_compile_definitions(dss_gravity PRIVATE DSS_GRAVITY_DIR="${DSS_GRAVITY_DIR}"
  DSS_GEOID_GRID="${DSS_GEOID_GRID}")
