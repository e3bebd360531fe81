# One Catch2 executable per room, each registered with ctest test by test.
include(Catch)
add_library(calib_catch_main STATIC catch_main.cpp)
target_link_libraries(calib_catch_main PUBLIC Catch2::Catch2)

foreach(room models io fe fe_static specimens fit cli bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt)
    add_subdirectory(${room})
  endif()
endforeach()
