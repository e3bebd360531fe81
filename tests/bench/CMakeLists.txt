# Benchmarks: built with the project, run by hand or with `ctest -L bench` (not in the default set).
if(TARGET calib_fe)
  add_executable(bench_hex bench_hex.cpp)
  target_link_libraries(bench_hex PRIVATE calib_fe)
  target_compile_options(bench_hex PRIVATE -O3)
  # CONFIGURATIONS keeps it out of a plain `ctest`; run with `ctest -C bench -L bench`.
  add_test(NAME bench_hex CONFIGURATIONS bench COMMAND bench_hex 5 100)
  set_tests_properties(bench_hex PROPERTIES LABELS bench)
endif()
