# synthetic: synthetic "laboratory" curves from a known material (experiments/tyre_synthetic):
# the virtual tests of specimens run with Table 1 of [KM07] and seeded noise, to test the
# calibration, never as measured data.
add_library(calib_synthetic STATIC synthetic.cpp)
target_include_directories(calib_synthetic PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(calib_synthetic PUBLIC calib_specimens)
