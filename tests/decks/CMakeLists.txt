# calculix_tests: the CalculiX (ccx) cross-check (decks/calculix.hpp) and the runnable specimen
# decks (decks/decks.hpp) run by ccx.
#
# Catch tags -> ctest: tests tagged [validation] (the full-size tension_y and prism runs, tens
# of seconds of ccx each on 2 cores) get the ctest LABEL "validation" and stay out of the quick
# default selection (ctest -LE validation); everything else is the default suite (LABEL calculix).
# A test prints "CALIB_SKIP: ..." and passes only when ccx is not installed; ctest shows it as
# skipped. Set CALIB_REQUIRE_CCX=1 (CI) to turn a missing ccx into a failure.
add_executable(calculix_tests calculix_deck_test.cpp calculix_homogeneous_test.cpp
                              calculix_embedded_test.cpp calculix_block_test.cpp
                              calculix_specimens_test.cpp deck_export_test.cpp)
target_link_libraries(calculix_tests PRIVATE calib_decks calib_calculix calib_specimens calib_fe
                                             calib_catch_main)
# OMP_NUM_THREADS=1 for calib's explicit runs: on these small meshes, with ccx and other tests
# sharing 2 cores, OpenMP threads wait on each other (tension block: 24 s with 2 threads, 1.7 s
# with 1). ccx itself gets RunOptions::threads (2), which the runner sets for the child only.
# TIMEOUT 900: the exported tension_y deck (ccx ~90 s on a loaded machine) beside calib's own
# run, which the AddressSanitizer build of the test command's second phase makes several
# times slower (timed out at 300 s there at load 6-10). A bound on a hung ccx, not a benchmark.
catch_discover_tests(calculix_tests EXTRA_ARGS -w NoTests TEST_SPEC "~[validation]~[long]~[verify]" TEST_PREFIX "calculix:"
  PROPERTIES SKIP_REGULAR_EXPRESSION "CALIB_SKIP:" TIMEOUT 900 LABELS calculix ENVIRONMENT OMP_NUM_THREADS=1)
# The long ones need two labels, calculix and long. catch_discover_tests flattens its PROPERTIES
# list, so LABELS "calculix;long" there becomes LABELS calculix plus a stray "long" property
# that swallows the rest (measured: the tests had neither label long nor OMP_NUM_THREADS). The
# labels are set instead after discovery, by a file ctest includes after Catch's (TEST_LIST
# names the discovered tests).
catch_discover_tests(calculix_tests EXTRA_ARGS -w NoTests TEST_SPEC "[long]~[validation]~[verify]" TEST_PREFIX "calculix:"
  TEST_LIST calculix_long_tests
  PROPERTIES SKIP_REGULAR_EXPRESSION "CALIB_SKIP:" TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/calculix_long_labels.cmake
  "if(calculix_long_tests)\n  set_tests_properties(\${calculix_long_tests} PROPERTIES LABELS \"calculix;long\")\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/calculix_long_labels.cmake)
# [verify]: whole exported specimen decks run by ccx (minutes), which the verification matrix
# (tests/verify) also covers row by row: LABEL verify, run by scripts/calib-run verify.
catch_discover_tests(calculix_tests EXTRA_ARGS -w NoTests TEST_SPEC "[verify]~[validation]" TEST_PREFIX "calculix:"
  TEST_LIST calculix_verify_tests
  PROPERTIES SKIP_REGULAR_EXPRESSION "CALIB_SKIP:" TIMEOUT 1800 ENVIRONMENT OMP_NUM_THREADS=1)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/calculix_verify_labels.cmake
  "if(calculix_verify_tests)\n  set_tests_properties(\${calculix_verify_tests} PROPERTIES LABELS \"calculix;verify\")\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/calculix_verify_labels.cmake)
catch_discover_tests(calculix_tests EXTRA_ARGS -w NoTests TEST_SPEC "[validation]" TEST_PREFIX "calculix:"
  PROPERTIES SKIP_REGULAR_EXPRESSION "CALIB_SKIP:" TIMEOUT 1800 LABELS validation ENVIRONMENT OMP_NUM_THREADS=1)
