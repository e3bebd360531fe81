# J2 plasticity (MAT_024) tests in their own executable, so this file and the room's
# CMakeLists.txt (target models_tests) can evolve independently; included from there with
# include(CMakeLists.j2.cmake). Paths are relative to this file, so any includer works.
add_executable(j2_tests ${CMAKE_CURRENT_LIST_DIR}/j2_test.cpp)
target_link_libraries(j2_tests PRIVATE calib_models calib_catch_main)
catch_discover_tests(j2_tests EXTRA_ARGS -w NoTests TEST_PREFIX "j2:")
