# calib/fe: the explicit FE engine (mesh, hexes, integrator, boundary conditions, energies) and
# the cord / wall / output parts written against nodes.hpp. Sources listed explicitly.
set(CALIB_FE_SOURCES mesh.cpp hex8.cpp hex8_stiffness.cpp boundary.cpp model.cpp)
# Parts owned by the cords/walls/output work; optional so that either side builds alone.
foreach(part cable embedded rigid_wall vtu)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cpp)
    list(APPEND CALIB_FE_SOURCES ${part}.cpp)
  endif()
endforeach()

add_library(calib_fe STATIC ${CALIB_FE_SOURCES})
target_include_directories(calib_fe PUBLIC ${PROJECT_SOURCE_DIR})
# calib_io for its atomic file writer (vtu.cpp): io sits beside fe, one floor above models.
target_link_libraries(calib_fe PUBLIC calib_models calib_io OpenMP::OpenMP_CXX)
# The hex kernel is compute-bound and vectorised across elements (hex8.cpp); -O3 even in
# RelWithDebInfo. No -ffast-math: the failure checks rely on NaN semantics; -fno-math-errno
# only drops errno writes so that sqrt vectorises inside the element loops.
target_compile_options(calib_fe PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3> -fno-math-errno)

# Belytschko-Tsay shells and node-to-surface contact (the plate impact).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/shell.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/shell.cmake)
endif()

# Eigen is the heavy header of this room: precompiled once for it.
if(CALIB_PCH)
  target_precompile_headers(calib_fe PRIVATE <Eigen/Dense>)
endif()
