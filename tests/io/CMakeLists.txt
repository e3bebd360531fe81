# io_tests: CSV reader, atomic writer, card export/read-back. Test data: tests/io/bad/ (one file
# per reader rule), experiments/treloar/ and the raw exports of experiments/vhb4910/; paths are
# passed in as compile definitions so the tests run from any working directory.
add_executable(io_tests
  csv_test.cpp
  history_test.cpp
  atomic_file_test.cpp
  cards_test.cpp
  cards_yeoh_test.cpp
  cards_prony_test.cpp
  nominal_test.cpp
  radioss_test.cpp
  html_test.cpp
  fixed_format_test.cpp
  inp_number_test.cpp
  text_test.cpp
)
target_link_libraries(io_tests PRIVATE calib_io calib_catch_main)
target_compile_definitions(io_tests PRIVATE
  CALIB_IO_BAD_DIR="${CMAKE_CURRENT_SOURCE_DIR}/bad"
  CALIB_TRELOAR_DIR="${PROJECT_SOURCE_DIR}/experiments/treloar"
  CALIB_VHB_DIR="${PROJECT_SOURCE_DIR}/experiments/vhb4910")
catch_discover_tests(io_tests EXTRA_ARGS -w NoTests)
# The exported Abaqus card run by CalculiX (cards_calculix_test.cpp): the ccx runner and job.dat
# parser live in calib_calculix (decks/calculix.hpp). Same ctest conventions as tests/decks:
# prefix "calculix:", label calculix, skipped (CALIB_SKIP) without ccx.
add_executable(io_calculix_tests cards_calculix_test.cpp)
target_link_libraries(io_calculix_tests PRIVATE calib_calculix calib_io calib_models calib_catch_main)
catch_discover_tests(io_calculix_tests EXTRA_ARGS -w NoTests TEST_PREFIX "calculix:"
  PROPERTIES SKIP_REGULAR_EXPRESSION "CALIB_SKIP:" TIMEOUT 300 LABELS calculix ENVIRONMENT OMP_NUM_THREADS=1)
