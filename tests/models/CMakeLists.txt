# models room tests: one executable, registered test by test (tests/CMakeLists.txt).
add_executable(models_tests
  laws_test.cpp
  homogeneous_test.cpp
  drucker_test.cpp)
target_link_libraries(models_tests PRIVATE calib_models calib_catch_main)
catch_discover_tests(models_tests EXTRA_ARGS -w NoTests)
include(CMakeLists.j2.cmake)
