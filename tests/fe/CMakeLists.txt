# Explicit engine tests. The default set is fast (seconds); longer runs carry LABEL validation.
add_executable(fe_tests
  hex_patch_test.cpp
  hex_uniaxial_test.cpp
  hex_timestep_test.cpp
  model_wave_test.cpp
  model_energy_test.cpp
  model_threads_test.cpp
  model_failure_test.cpp)
target_link_libraries(fe_tests PRIVATE calib_fe calib_catch_main)
catch_discover_tests(fe_tests EXTRA_ARGS -w NoTests)

# Cords / walls / output tests written by the other half of the FE work: built when present.
file(GLOB CORD_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/cords_*_test.cpp)
if(CORD_TESTS)
  add_executable(fe_cords_tests ${CORD_TESTS})
  target_link_libraries(fe_cords_tests PRIVATE calib_fe calib_catch_main)
  catch_discover_tests(fe_cords_tests EXTRA_ARGS -w NoTests TEST_SPEC "~[validation]")
  catch_discover_tests(fe_cords_tests EXTRA_ARGS -w NoTests TEST_SPEC "[validation]" TEST_PREFIX "validation:"
                       PROPERTIES LABELS validation)
endif()

# Shell and contact tests (tests/fe/shell.cmake: fe_shell_tests).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/shell.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/shell.cmake)
endif()
