# One Catch2 executable per room, each registered with ctest test by test.
# ctest labels (from Catch tags): validation (slow physics checks: `calib-run validation`), bench
# (timings), mpi, calculix (runs ccx) and long. A [long] test is in the default suite, but the
# sanitizer phase (scripts/sanitize-phase) leaves it out: they are the suite's slowest
# FE runs and fits (5-100 s each in Release on a 2-core machine, ~10x that under ASan + UBSan), whose
# time is the same kernels run for many more steps. Which shorter tests reach the same code there
# is listed in tests/README.md.
include(Catch)
# Test sources are compiled at -O1 (calib_test_options): they hold assertions and set-up, while the
# kernels they drive are compiled at the libraries' -O3. -O1 cuts the suite's compile time by a
# quarter (docs/testing.md) and leaves its run time unchanged within noise. Debug builds keep -O0.
set(calib_test_options $<$<NOT:$<CONFIG:Debug>>:-O1>)
add_library(calib_catch_main STATIC catch_main.cpp)
target_link_libraries(calib_catch_main PUBLIC Catch2::Catch2 OpenMP::OpenMP_CXX)
target_compile_options(calib_catch_main PRIVATE ${calib_test_options})
# Every test source includes catch2/catch.hpp and most reach Eigen through calib/fe: the two are
# precompiled once, in calib_test_pch, and reused by every test executable (calib_configure_tests
# below). GCC takes a precompiled header only under the same flags, so every test links OpenMP
# through the Catch2 main, as calib/fe's users do. catch_main.cpp defines CATCH_CONFIG_MAIN
# before its include, so it cannot use it.
if(CALIB_PCH)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp
       CONTENT "// Anchor of the test suite's precompiled header (tests/CMakeLists.txt).\n")
  add_library(calib_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp)
  target_link_libraries(calib_test_pch PUBLIC Catch2::Catch2 Eigen3::Eigen OpenMP::OpenMP_CXX)
  target_precompile_headers(calib_test_pch PRIVATE <catch2/catch.hpp> <Eigen/Dense>)
  target_compile_options(calib_test_pch PRIVATE ${calib_test_options})
endif()

# Benchmarks and hand-run tools stay out of the default build (the test job builds what the suite
# runs): `cmake --build build --target calib_bench` / `calib_tools` builds them.
add_custom_target(calib_bench)
add_custom_target(calib_tools)

add_subdirectory(models)
add_subdirectory(io)
add_subdirectory(fe)
add_subdirectory(fe_static)
add_subdirectory(specimens)
add_subdirectory(validation)
add_subdirectory(synthetic)
add_subdirectory(decks)
add_subdirectory(fit)
add_subdirectory(cli)
add_subdirectory(bench)
add_subdirectory(verify)
add_subdirectory(docs)

# Each executable of the rooms above that links the Catch2 main is a test: it takes the test
# options and reuses the precompiled header (built under the same options, as GCC requires).
function(calib_configure_tests dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(libs ${t} LINK_LIBRARIES)
    if(libs MATCHES "calib_catch_main")
      target_compile_options(${t} PRIVATE ${calib_test_options})
      if(CALIB_PCH)
        target_precompile_headers(${t} REUSE_FROM calib_test_pch)
      endif()
    endif()
  endforeach()
endfunction()
# The benchmarks (bench/) keep the release options: what they time is compiled as users build it.
foreach(room models io fe fe_static specimens validation synthetic decks fit cli verify)
  calib_configure_tests(${room})
endforeach()
