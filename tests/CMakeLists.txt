# One Catch2 executable per room, each registered with ctest test by test.
# ctest labels (from Catch tags): validation (slow physics checks: `calib-run validation`), bench
# (timings), mpi, calculix (runs ccx) and long. A [long] test is in the default suite, but the
# sanitizer phase (scripts/sanitize-phase) leaves it out: they are the suite's slowest
# FE runs and fits (5-100 s each in Release on a 2-core machine, ~10x that under ASan + UBSan), whose
# time is the same kernels run for many more steps. Which shorter tests reach the same code there
# is listed in tests/README.md.
include(Catch)
add_library(calib_catch_main STATIC catch_main.cpp)
target_link_libraries(calib_catch_main PUBLIC Catch2::Catch2)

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
