# libFuzzer targets for calib's input readers (docs/testing.md "Sanitizers and fuzzing").
# Configured only with -DCALIB_FUZZ=ON and Clang (top-level CMakeLists.txt); meant to be built
# together with -DCALIB_SANITIZE=ON so that the readers themselves carry ASan + UBSan checks.
#
# libFuzzer steers by coverage, so the code under test must be instrumented too, not only the
# harness: the reader libraries get -fsanitize=fuzzer-no-link (coverage counters, no fuzzer
# main). Only these two libraries: instrumenting the FE engine would slow the sanitized test
# suite, which is built in the same tree, for no gain (the readers never simulate).
foreach(lib calib_io calib_fit)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

set(_calib_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
foreach(target fuzz_csv fuzz_fit_definition)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE ${_calib_fuzz_flags})
  target_link_options(${target} PRIVATE ${_calib_fuzz_flags})
endforeach()
target_link_libraries(fuzz_csv PRIVATE calib_io)
target_link_libraries(fuzz_fit_definition PRIVATE calib_fit calib_io)

# Replay every committed seed once (libFuzzer runs file arguments and exits; it writes nothing
# when given files rather than folders), so the corpus is a regression test in the sanitizer
# build's default ctest selection. The bounded fuzz runs themselves are in scripts/calib-run.
foreach(pair "fuzz_csv:csv" "fuzz_fit_definition:fit_definition")
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 target)
  list(GET pair 1 corpus)
  file(GLOB _seeds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}/*)
  add_test(NAME fuzz:${corpus}:seeds COMMAND ${target} ${_seeds})
  set_tests_properties(fuzz:${corpus}:seeds PROPERTIES LABELS fuzz)
endforeach()
