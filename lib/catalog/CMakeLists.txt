# The built-in star catalog: generated at build time from KStars' stars.dat (Debian package
# kstars-data, downloaded and unpacked into build/deps/kstars-data, never committed) into a
# constant, id-sorted packed table. Two variants with one API (catalog.hpp); link one of them.
set(DSS_FIRMWARE_CATALOG_VMAX "6.5" CACHE STRING "V magnitude limit of the firmware star catalog")
set(DSS_HOST_CATALOG_VMAX "9.0" CACHE STRING "V magnitude limit of the host star catalog (the source stops at 8.99)")
set(DSS_KSTARS_STARS_DAT "" CACHE FILEPATH "KStars stars.dat; empty: fetch kstars-data into build/deps/kstars-data")
set(DSS_PYTHON3 "/usr/bin/python3" CACHE FILEPATH "Python 3 that runs the catalog generator")

if(DSS_KSTARS_STARS_DAT)
  set(dss_stars_dat "${DSS_KSTARS_STARS_DAT}")
else()
  execute_process(
    COMMAND "${PROJECT_SOURCE_DIR}/scripts/catalog/fetch_kstars_data"
    OUTPUT_VARIABLE dss_stars_dat RESULT_VARIABLE dss_fetch_rc OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT dss_fetch_rc EQUAL 0)
    message(FATAL_ERROR "could not fetch kstars-data (scripts/catalog/fetch_kstars_data failed); "
                        "set DSS_KSTARS_STARS_DAT to a copy of usr/share/kstars/stars.dat")
  endif()
endif()
if(NOT EXISTS "${dss_stars_dat}")
  message(FATAL_ERROR "star catalog source ${dss_stars_dat} does not exist")
endif()

# The catalog tests read the source too (to check the packed table against it line by line).
set(DSS_STARS_DAT_PATH "${dss_stars_dat}" CACHE INTERNAL "star catalog source of the generated tables")

set(dss_catalog_generator "${PROJECT_SOURCE_DIR}/scripts/catalog/generate_catalog.py")

function(dss_add_catalog variant vmax)
  set(table_cpp "${CMAKE_CURRENT_BINARY_DIR}/catalog_table_${variant}.cpp")
  add_custom_command(
    OUTPUT "${table_cpp}"
    COMMAND "${DSS_PYTHON3}" "${dss_catalog_generator}" "${dss_stars_dat}" "${table_cpp}"
            --vmax "${vmax}" --variant "${variant}"
    DEPENDS "${dss_catalog_generator}" "${dss_stars_dat}"
            "${CMAKE_CURRENT_SOURCE_DIR}/packed_star.hpp"
    COMMENT "Generating the ${variant} star catalog (V <= ${vmax})"
    VERBATIM)
  add_library(dss_catalog_${variant} STATIC catalog.cpp identify.cpp "${table_cpp}")
  target_include_directories(dss_catalog_${variant} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
  target_link_libraries(dss_catalog_${variant} PUBLIC dss_core PRIVATE dss_warnings dss_firmware_codegen)
endfunction()

dss_add_catalog(firmware "${DSS_FIRMWARE_CATALOG_VMAX}")
if(NOT DSS_TARGET_MCU)
  dss_add_catalog(host "${DSS_HOST_CATALOG_VMAX}")
endif()
