# calib_calculix: the CalculiX (ccx) deck writer (calculix.cpp), runner and job.dat parser
# (calculix_run.cpp); one interface, specimens/calculix.hpp.
# Included from specimens/CMakeLists.txt with include(calculix.cmake); paths are relative to this
# file so that it also works when included from elsewhere.
add_library(calib_calculix STATIC ${CMAKE_CURRENT_LIST_DIR}/calculix.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calculix_run.cpp)
target_include_directories(calib_calculix PUBLIC ${CMAKE_CURRENT_LIST_DIR}/..)
target_link_libraries(calib_calculix PUBLIC calib_fe calib_io)
