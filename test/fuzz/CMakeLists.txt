# Fuzz targets (libFuzzer's LLVMFuzzerTestOneInput). With clang they link -fsanitize=fuzzer for
# real fuzzing:  CXX=clang++ cmake -B build/fuzz -DDSS_FUZZ=ON && build/fuzz/bin/fuzz_frame_commands
# With g++ (the ordinary builds) they link a replay driver that runs seeds and mutated inputs,
# so every test run exercises them.
option(DSS_FUZZ "Link fuzz targets with libFuzzer (clang only)" OFF)

function(dss_add_fuzz_target name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE dss_protocol dss_warnings)
  if(DSS_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    target_sources(${name} PRIVATE fuzz_replay_main.cpp)
    add_test(NAME fuzz.${name} COMMAND ${name})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS unit TIMEOUT 60
      PASS_REGULAR_EXPRESSION "no invariant broken")
  endif()
endfunction()

dss_add_fuzz_target(fuzz_frame_commands)
