# models room tests: one executable, registered test by test (tests/CMakeLists.txt).
add_executable(models_tests
  laws_test.cpp
  homogeneous_test.cpp
  drucker_test.cpp
  rubber_law_test.cpp
  yeoh_test.cpp
  viscoelastic_point_test.cpp)
target_link_libraries(models_tests PRIVATE calib_models calib_catch_main)
catch_discover_tests(models_tests EXTRA_ARGS -w NoTests)

# J2 plasticity (MAT_024) tests, ctest names prefixed "j2:".
add_executable(j2_tests j2_test.cpp)
target_link_libraries(j2_tests PRIVATE calib_models calib_catch_main)
catch_discover_tests(j2_tests EXTRA_ARGS -w NoTests TEST_PREFIX "j2:")

# The Prony series at the material point against closed forms and CVODE, ctest names "prony:".
add_executable(prony_tests prony_test.cpp)
target_link_libraries(prony_tests PRIVATE calib_models SUNDIALS::cvode SUNDIALS::nvecserial
                      calib_catch_main)
catch_discover_tests(prony_tests EXTRA_ARGS -w NoTests TEST_PREFIX "prony:")
