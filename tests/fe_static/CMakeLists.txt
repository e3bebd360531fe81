# Static-equilibrium path tests (fast: well under a minute), its benchmarks (LABEL bench, target
# calib_bench) and the bifurcation tool of docs/prism-bifurcation.md (target calib_tools).
add_executable(fe_static_tests
  static_homogeneous_test.cpp
  static_parts_test.cpp
  static_cords_test.cpp
  static_vs_explicit_test.cpp
  stiffness_test.cpp
  exact_tangent_test.cpp
  bifurcation_test.cpp)
target_link_libraries(fe_static_tests PRIVATE calib_fe_static calib_catch_main)
catch_discover_tests(fe_static_tests EXTRA_ARGS -w NoTests)

add_executable(bench_static EXCLUDE_FROM_ALL bench_static.cpp)
target_link_libraries(bench_static PRIVATE calib_fe_static)
add_test(NAME bench_static COMMAND bench_static)
set_tests_properties(bench_static PROPERTIES LABELS bench)

add_executable(bench_static_tangent EXCLUDE_FROM_ALL bench_tangent.cpp)
target_link_libraries(bench_static_tangent PRIVATE calib_fe_static calib_synthetic)
add_test(NAME bench_static_tangent COMMAND bench_static_tangent)
set_tests_properties(bench_static_tangent PROPERTIES LABELS bench)
add_dependencies(calib_bench bench_static bench_static_tangent)

# The eigenvalue table of docs/prism-bifurcation.md (run by hand; no ctest entry).
add_executable(prism_bifurcation EXCLUDE_FROM_ALL prism_bifurcation.cpp)
target_link_libraries(prism_bifurcation PRIVATE calib_fe_static calib_specimens)
add_dependencies(calib_tools prism_bifurcation)
