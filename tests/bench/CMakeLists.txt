# Benchmarks: built with the project, run by hand or with `ctest -L bench` (not in the default set).
if(TARGET calib_fe)
  add_executable(bench_hex bench_hex.cpp)
  target_link_libraries(bench_hex PRIVATE calib_fe)
  target_compile_options(bench_hex PRIVATE -O3)
  # CONFIGURATIONS keeps it out of a plain `ctest`; run with `ctest -C bench -L bench`.
  add_test(NAME bench_hex CONFIGURATIONS bench COMMAND bench_hex 5 100)
  set_tests_properties(bench_hex PROPERTIES LABELS bench)
endif()
# Full-step overhead outside the hex kernel (1 hex and the tension_x specimen).
if(TARGET calib_fe AND TARGET calib_specimens)
  add_executable(bench_step bench_step.cpp)
  target_link_libraries(bench_step PRIVATE calib_specimens calib_fe)
  target_compile_options(bench_step PRIVATE -O3)
  add_test(NAME bench_step CONFIGURATIONS bench COMMAND bench_step all 2000 5)
  set_tests_properties(bench_step PROPERTIES LABELS bench)
endif()
