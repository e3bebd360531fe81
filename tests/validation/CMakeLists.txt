# [KM07] section 7 plate impact (validation/plate_impact*): bookkeeping and a 0.05 ms run in the
# default suite, the full 3.5 ms event under LABEL validation; the contact-history definitions on
# hand-made traces.
add_executable(plate_impact_tests plate_impact_test.cpp plate_impact_study_test.cpp
                                  plate_impact_contact_test.cpp)
target_link_libraries(plate_impact_tests PRIVATE calib_validation calib_catch_main)
catch_discover_tests(plate_impact_tests EXTRA_ARGS -w NoTests TEST_SPEC "~[validation]")
catch_discover_tests(plate_impact_tests EXTRA_ARGS -w NoTests TEST_SPEC "[validation]" TEST_PREFIX "validation:"
                     PROPERTIES LABELS validation)
