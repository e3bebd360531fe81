# calib_specimen_decks: runnable LS-DYNA and CalculiX decks of the virtual tests with the
# calibrated material (specimens/decks.hpp). Included from specimens/CMakeLists.txt; needs the
# CalculiX deck writer (calculix.cmake) and the material cards of calib/io.
add_library(calib_specimen_decks STATIC ${CMAKE_CURRENT_LIST_DIR}/decks.cpp)
target_include_directories(calib_specimen_decks PUBLIC ${CMAKE_CURRENT_LIST_DIR}/..)
target_link_libraries(calib_specimen_decks PUBLIC calib_specimens calib_calculix calib_io fmt::fmt)
