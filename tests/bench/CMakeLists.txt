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
# Cost per cable element-cycle (shared-node cords on the 20x20x20 block).
if(TARGET calib_fe)
  add_executable(bench_cable bench_cable.cpp)
  target_link_libraries(bench_cable PRIVATE calib_fe)
  target_compile_options(bench_cable PRIVATE -O3)
  add_test(NAME bench_cable CONFIGURATIONS bench COMMAND bench_cable 7 2000)
  set_tests_properties(bench_cable PROPERTIES LABELS bench)
endif()
# The [KM07] section 7 plate impact to a given end time (profiling;
# docs/validation-plate-impact.md "Cost").
if(TARGET calib_specimens AND EXISTS ${PROJECT_SOURCE_DIR}/specimens/plate_impact.cpp)
  add_executable(bench_plate_impact bench_plate_impact.cpp)
  target_link_libraries(bench_plate_impact PRIVATE calib_specimens)
  add_test(NAME bench_plate_impact CONFIGURATIONS bench COMMAND bench_plate_impact 0.3)
  set_tests_properties(bench_plate_impact PROPERTIES LABELS bench)
endif()
# Per-cycle penetration trace of the section 8 full-scale case (run by hand, no ctest entry).
if(TARGET calib_specimens AND EXISTS ${PROJECT_SOURCE_DIR}/specimens/plate_impact.cpp)
  add_executable(trace_penetration trace_penetration.cpp)
  target_link_libraries(trace_penetration PRIVATE calib_specimens)
endif()
