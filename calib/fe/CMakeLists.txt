# calib/fe: the explicit FE engine (mesh, hexes, integrator, boundary conditions, energies), the
# cords, rigid walls and VTU output written against nodes.hpp, and the Belytschko-Tsay shells
# with node-to-surface contact.
add_library(calib_fe STATIC
  mesh.cpp
  hex8.cpp
  hex8_stiffness.cpp
  boundary.cpp
  model.cpp
  cable.cpp
  embedded.cpp
  rigid_wall.cpp
  vtu.cpp
  shell.cpp
  contact.cpp)
target_include_directories(calib_fe PUBLIC ${PROJECT_SOURCE_DIR})
# calib_io for its atomic file writer (vtu.cpp): io sits beside fe, one floor above models.
target_link_libraries(calib_fe PUBLIC calib_models calib_io OpenMP::OpenMP_CXX)
# The hex kernel is compute-bound and vectorised across elements (hex8.cpp); -O3 even in
# RelWithDebInfo. No -ffast-math: the failure checks rely on NaN semantics; -fno-math-errno
# only drops errno writes so that sqrt vectorises inside the element loops.
target_compile_options(calib_fe PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3> -fno-math-errno)
# File by file even with CALIB_UNITY: batching would let the compiler inline across files and so
# move where it contracts a * b + c into an FMA; the engine's results must not depend on that.
set_target_properties(calib_fe PROPERTIES UNITY_BUILD OFF)

# Eigen is the heavy header of this room: precompiled once for it.
if(CALIB_PCH)
  target_precompile_headers(calib_fe PRIVATE <Eigen/Dense>)
endif()
