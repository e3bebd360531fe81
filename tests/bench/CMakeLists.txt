# Benchmarks: out of the default build and suite. `scripts/calib-run bench` builds the target
# calib_bench and runs them (`ctest -C bench -L bench`; CONFIGURATIONS keeps them out of a plain
# ctest run). Timings are printed, never asserted.
add_executable(bench_hex EXCLUDE_FROM_ALL bench_hex.cpp)
target_link_libraries(bench_hex PRIVATE calib_fe)
target_compile_options(bench_hex PRIVATE -O3)
add_test(NAME bench_hex CONFIGURATIONS bench COMMAND bench_hex 5 100)
set_tests_properties(bench_hex PROPERTIES LABELS bench)

# Full-step overhead outside the hex kernel (1 hex and the tension_x specimen).
add_executable(bench_step EXCLUDE_FROM_ALL bench_step.cpp)
target_link_libraries(bench_step PRIVATE calib_specimens calib_fe)
target_compile_options(bench_step PRIVATE -O3)
add_test(NAME bench_step CONFIGURATIONS bench COMMAND bench_step all 2000 5)
set_tests_properties(bench_step PROPERTIES LABELS bench)

# Cost per cable element-cycle (shared-node cords on the 20x20x20 block).
add_executable(bench_cable EXCLUDE_FROM_ALL bench_cable.cpp)
target_link_libraries(bench_cable PRIVATE calib_fe)
target_compile_options(bench_cable PRIVATE -O3)
add_test(NAME bench_cable CONFIGURATIONS bench COMMAND bench_cable 7 2000)
set_tests_properties(bench_cable PROPERTIES LABELS bench)

# The [KM07] section 7 plate impact to a given end time (profiling;
# docs/validation-plate-impact.md "Cost").
add_executable(bench_plate_impact EXCLUDE_FROM_ALL bench_plate_impact.cpp)
target_link_libraries(bench_plate_impact PRIVATE calib_validation)
add_test(NAME bench_plate_impact CONFIGURATIONS bench COMMAND bench_plate_impact 0.3)
set_tests_properties(bench_plate_impact PROPERTIES LABELS bench)

# Per-cycle penetration trace of the section 8 full-scale case (a tool run by hand, no ctest entry).
add_executable(trace_penetration EXCLUDE_FROM_ALL trace_penetration.cpp)
target_link_libraries(trace_penetration PRIVATE calib_validation)

# The LS-DYNA MAT_077_H and OpenRadioss LAW42 viscous forms against calib's Prony law on the
# specimens' histories (a tool run by hand, no ctest entry; docs/cards.md).
add_executable(prony_forms EXCLUDE_FROM_ALL prony_forms.cpp)
target_link_libraries(prony_forms PRIVATE calib_models)

add_dependencies(calib_bench bench_hex bench_step bench_cable bench_plate_impact)
add_dependencies(calib_tools trace_penetration prony_forms)
