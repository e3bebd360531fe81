# decks: the solver decks of the virtual tests and the validation case, and the CalculiX runner.
# calib_calculix: the CalculiX (ccx) deck writer, runner and job.dat parser (calculix.hpp), on
# calib/fe's meshes alone; calib_decks: runnable LS-DYNA and CalculiX decks of the specimens and
# of the plate impact with the calibrated material (decks.hpp).
add_library(calib_calculix STATIC calculix.cpp calculix_run.cpp)
target_include_directories(calib_calculix PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(calib_calculix PUBLIC calib_fe calib_io)

add_library(calib_decks STATIC decks.cpp)
target_include_directories(calib_decks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(calib_decks PUBLIC calib_validation calib_specimens calib_calculix calib_io fmt::fmt)
