# Fuzz targets: each fuzz_<name>.cpp defines libFuzzer's
#   extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
# and std::abort()s on any broken invariant; seeds live in corpus/<name>/.
#
# With DSS_FUZZ (the `fuzz` preset: clang, ASan + UBSan, binary dir build/fuzz) every target links
# libFuzzer; scripts/fuzz builds `dss_fuzz_all` and runs each for a fixed time. Adding a target:
# one line `dss_add_fuzz_target(<name> <libraries...>)` below and its name in scripts/fuzz.
#
# In the ordinary g++ builds (no libFuzzer) the frame/command decoder target also links a replay
# driver that runs seeds and structured mutations of valid frames, so every ctest run exercises it.
if(DSS_FUZZ)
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
  dss_add_fuzz_target(frame_commands dss_protocol)
  # clang also flags what g++ accepts in the protocol and host readers (float fix-message fields
  # widened to double, a constant unused): warnings there, not errors, in this clang-only build.
  target_compile_options(dss_protocol PRIVATE -Wno-error=double-promotion -Wno-error=unused-const-variable)
  target_compile_options(dss_host PRIVATE -Wno-error=double-promotion -Wno-error=unused-const-variable)
  dss_add_fuzz_target(host_inputs dss_host)
else()
  add_executable(fuzz_frame_commands fuzz_frame_commands.cpp fuzz_replay_main.cpp)
  target_link_libraries(fuzz_frame_commands PRIVATE dss_protocol dss_warnings)
  add_test(NAME fuzz.fuzz_frame_commands COMMAND fuzz_frame_commands)
  set_tests_properties(fuzz.fuzz_frame_commands PROPERTIES LABELS unit TIMEOUT 60
    PASS_REGULAR_EXPRESSION "no invariant broken")
endif()
