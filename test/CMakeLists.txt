find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# Each area adds its own test executable(s) in its folder.
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(catalog)
add_subdirectory(astro)
add_subdirectory(bench)
add_subdirectory(firmware)
