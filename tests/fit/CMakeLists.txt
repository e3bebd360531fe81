# calib/fit tests: one executable; the default suite stays under a few minutes on 2 cores,
# longer runs carry the ctest label "validation" (Catch tag [validation]).
add_executable(fit_tests fit_framework_test.cpp fit_fe_test.cpp plot_test.cpp report_html_test.cpp identifiability_test.cpp
                         yeoh_fit_test.cpp history_fit_test.cpp
                         peer_calculix_test.cpp quasi_static_guard_fit_test.cpp rate_fit_test.cpp)
target_link_libraries(fit_tests PRIVATE calib_fit calib_synthetic calib_catch_main)
target_compile_definitions(fit_tests PRIVATE CALIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(fit_tests EXTRA_ARGS -w NoTests TEST_SPEC "~[validation]~[chromium]~[long]")
# [long]: default-suite fits of FE specimens that take 10-60 s in Release (peer_calculix_test.cpp);
# LABEL long keeps them out of the sanitizer phase (tests/CMakeLists.txt).
catch_discover_tests(fit_tests EXTRA_ARGS -w NoTests TEST_SPEC "[long]~[validation]~[chromium]" PROPERTIES LABELS long)
catch_discover_tests(fit_tests EXTRA_ARGS -w NoTests TEST_SPEC "[validation]" TEST_PREFIX "validation:" PROPERTIES LABELS validation)
# [KM07] Eq. 6 with the paper's (dy/fz) values: beta = 28.572 / 9.365 = 3.051 (printed 3.047).
# The output is matched by grep inside bash with pipefail, not by PASS_REGULAR_EXPRESSION (which
# makes ctest ignore the exit code): calib must exit 0 and print beta 3.0509.
add_test(NAME fit_cli:scale_cords COMMAND bash -c "set -o pipefail; \"$0\" scale-cords --fine 9.365 --coarse 28.572 --json | grep -E '\"beta\": 3\\.0509'"
                                  $<TARGET_FILE:calib>)
# report.html rendered by headless Chromium (report_html_test.cpp): its own ctest entry so that a
# machine without chromium shows it as skipped, not passed; CALIB_REQUIRE_CHROMIUM=1 makes that a
# failure instead. The test bounds chromium itself at 60 s (coreutils timeout).
add_test(NAME fit:report_html_chromium COMMAND fit_tests "[chromium]")
set_tests_properties(fit:report_html_chromium PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: chromium not found" TIMEOUT 120)

# MPI fits (calib/fit/mpi_pool.hpp, -DCALIB_MPI=ON): mpirun -np 2 and 3 against serial, and a
# rank killed mid-fit then resumed (tests/fit/mpi_fit_test.sh). LABEL mpi.
if(CALIB_MPI AND TARGET calib_mpi)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_test(NAME mpi_fit COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_fit_test.sh $<TARGET_FILE:calib_mpi> ${MPIEXEC_EXECUTABLE}
                                ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_fit_work)
  set_tests_properties(mpi_fit PROPERTIES LABELS mpi TIMEOUT 1200)
endif()

# The generator of experiments/peer_calculix (scripts/make-peer-curves builds and runs it): calib's
# specimen meshes as CalculiX decks, solved by ccx, written as the CSVs that tests/fit's
# peer_calculix_test fits. Not run by ctest (ccx takes minutes per case).
add_executable(make_peer_curves EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/scripts/make_peer_curves.cpp)
add_dependencies(calib_tools make_peer_curves)
target_link_libraries(make_peer_curves PRIVATE calib_decks calib_calculix calib_specimens calib_io fmt::fmt)
