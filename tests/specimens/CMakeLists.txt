# Virtual-laboratory tests. Default set: fast (< 3 min on 2 cores); LABEL validation: the slow
# ones (paper speed 0.5 m/s, mesh halving). bench_specimens: LABEL bench. The contact's
# slip-to-roll check on shells (contact_rolling_test.cpp, 3 s) is here for the cylinder mesh of
# specimens/meshes.hpp.
add_executable(specimens_tests specimens_test.cpp findings_test.cpp static_vs_explicit_test.cpp
                               viscoelastic_test.cpp
                               quasi_static_guard_test.cpp contact_rolling_test.cpp)
# calib_synthetic: Table 1 of [KM07] (synthetic/synthetic.hpp table1_material()).
target_link_libraries(specimens_tests PRIVATE calib_specimens calib_synthetic calib_catch_main)
catch_discover_tests(specimens_tests EXTRA_ARGS -w NoTests TEST_SPEC "~[validation]~[long]~[verify]")
catch_discover_tests(specimens_tests EXTRA_ARGS -w NoTests TEST_SPEC "[long]~[validation]~[verify]" PROPERTIES LABELS long)
# [verify]: checks the verification matrix (tests/verify) also covers; scripts/calib-run verify.
catch_discover_tests(specimens_tests EXTRA_ARGS -w NoTests TEST_SPEC "[verify]~[validation]" PROPERTIES LABELS verify)
catch_discover_tests(specimens_tests EXTRA_ARGS -w NoTests TEST_SPEC "[validation]" TEST_PREFIX "validation:"
                     PROPERTIES LABELS validation)

add_executable(bench_specimens EXCLUDE_FROM_ALL ../bench/bench_specimens.cpp)
target_link_libraries(bench_specimens PRIVATE calib_specimens calib_synthetic)
add_test(NAME bench_specimens COMMAND bench_specimens --repeats 3)
set_tests_properties(bench_specimens PROPERTIES LABELS bench)
add_dependencies(calib_bench bench_specimens)
