# The synthetic sets (synthetic/synthetic.hpp): experiments/tyre_synthetic and its embedded twin
# regenerated and compared with the committed files ([long]).
add_executable(synthetic_tests synthetic_set_test.cpp)
target_link_libraries(synthetic_tests PRIVATE calib_synthetic calib_catch_main)
target_compile_definitions(synthetic_tests PRIVATE CALIB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(synthetic_tests EXTRA_ARGS -w NoTests TEST_SPEC "[long]~[validation]~[verify]" PROPERTIES LABELS long)
