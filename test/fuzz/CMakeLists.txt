# libFuzzer targets (clang only: configure with the `fuzz` preset, binary dir build/fuzz).
# Every target links libFuzzer's main and ASan + UBSan; the code under test is instrumented by
# the global flags set in the top-level CMakeLists when DSS_FUZZ is ON.
#
# Adding a target (e.g. the firmware's command decoder): write fuzz_<name>.cpp with
#   extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
# that feeds the bytes to the decoder and std::abort()s on any broken invariant, put a few valid
# inputs under corpus/<name>/, and add one line below:
#   dss_add_fuzz_target(<name> <libraries...>)
# scripts/fuzz then builds and runs it with the others.
add_custom_target(dss_fuzz_all)

function(dss_add_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(dss_fuzz_all fuzz_${name})
endfunction()

dss_add_fuzz_target(nsp_parser dss_drivers)
dss_add_fuzz_target(d801_parser dss_drivers)
dss_add_fuzz_target(st16_driver dss_drivers dss_hal_fake)
dss_add_fuzz_target(d801_driver dss_drivers dss_hal_fake)
