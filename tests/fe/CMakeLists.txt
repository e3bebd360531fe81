# Explicit engine tests. The default set is fast (seconds); longer runs carry LABEL validation.
add_executable(fe_tests
  hex_kernel_test.cpp
  hex_patch_test.cpp
  hex_uniaxial_test.cpp
  hex_timestep_test.cpp
  model_wave_test.cpp
  model_energy_test.cpp
  model_threads_test.cpp
  model_failure_test.cpp
  hex_viscoelastic_test.cpp)
target_link_libraries(fe_tests PRIVATE calib_fe calib_catch_main)
catch_discover_tests(fe_tests EXTRA_ARGS -w NoTests)

# Cords, rigid walls and VTU output.
add_executable(fe_cords_tests
  cords_cable_test.cpp
  cords_embedded_test.cpp
  cords_law_test.cpp
  cords_vtu_test.cpp
  cords_wall_test.cpp)
target_link_libraries(fe_cords_tests PRIVATE calib_fe calib_catch_main)
catch_discover_tests(fe_cords_tests EXTRA_ARGS -w NoTests TEST_SPEC "~[validation]")
catch_discover_tests(fe_cords_tests EXTRA_ARGS -w NoTests TEST_SPEC "[validation]" TEST_PREFIX "validation:"
                     PROPERTIES LABELS validation)

# Belytschko-Tsay shells and node-to-surface contact. Fast by default (each < ~20 s); the kernel
# timing [bench] gets the ctest label bench, out of the default suite (tests/README.md).
add_executable(fe_shell_tests
  contact_friction_test.cpp
  shell_cantilever_test.cpp
  shell_energy_test.cpp
  shell_kernel_test.cpp
  shell_membrane_test.cpp
  shell_plate_test.cpp)
target_link_libraries(fe_shell_tests PRIVATE calib_fe calib_catch_main)
catch_discover_tests(fe_shell_tests EXTRA_ARGS -w NoTests TEST_SPEC "~[bench]")
catch_discover_tests(fe_shell_tests EXTRA_ARGS -w NoTests TEST_SPEC "[bench]" PROPERTIES LABELS bench)
