# Virtual-laboratory tests. Default set: fast (< 3 min on 2 cores); LABEL validation: the slow
# ones (paper speed 0.5 m/s, mesh halving). bench_specimens: LABEL bench.
if(TARGET calib_specimens)
  add_executable(specimens_tests specimens_test.cpp findings_test.cpp static_vs_explicit_test.cpp synthetic_set_test.cpp
                 quasi_static_guard_test.cpp)
  target_link_libraries(specimens_tests PRIVATE calib_specimens calib_catch_main)
  target_compile_definitions(specimens_tests PRIVATE CALIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(specimens_tests EXTRA_ARGS -w NoTests TEST_SPEC "~[validation]~[long]~[verify]")
  catch_discover_tests(specimens_tests EXTRA_ARGS -w NoTests TEST_SPEC "[long]~[validation]~[verify]" PROPERTIES LABELS long)
  # [verify]: checks the verification matrix (tests/verify) also covers; scripts/calib-run verify.
  catch_discover_tests(specimens_tests EXTRA_ARGS -w NoTests TEST_SPEC "[verify]~[validation]" PROPERTIES LABELS verify)
  catch_discover_tests(specimens_tests EXTRA_ARGS -w NoTests TEST_SPEC "[validation]" TEST_PREFIX "validation:"
                       PROPERTIES LABELS validation)

  add_executable(bench_specimens ../bench/bench_specimens.cpp)
  target_link_libraries(bench_specimens PRIVATE calib_specimens)
  add_test(NAME bench_specimens COMMAND bench_specimens --repeats 3)
  set_tests_properties(bench_specimens PROPERTIES LABELS bench)
endif()

# [KM07] section 7 plate impact (specimens/plate_impact.*): bookkeeping and a 0.05 ms run in the
# default suite, the full 3.5 ms event under LABEL validation; and the contact's slip-to-roll
# check on the same shells (contact_rolling_test.cpp, 3 s: it needs the cylinder mesh of specimens).
if(TARGET calib_specimens AND EXISTS ${PROJECT_SOURCE_DIR}/specimens/plate_impact.cpp)
  add_executable(plate_impact_tests plate_impact_test.cpp plate_impact_study_test.cpp contact_rolling_test.cpp)
  target_link_libraries(plate_impact_tests PRIVATE calib_specimens calib_catch_main)
  catch_discover_tests(plate_impact_tests EXTRA_ARGS -w NoTests TEST_SPEC "~[validation]")
  catch_discover_tests(plate_impact_tests EXTRA_ARGS -w NoTests TEST_SPEC "[validation]" TEST_PREFIX "validation:"
                       PROPERTIES LABELS validation)
endif()
