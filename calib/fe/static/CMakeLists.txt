# calib/fe/static: the static-equilibrium path (KINSOL Newton + line search, coloured FD tangent,
# CHOLMOD supernodal Cholesky as a custom SUNLinearSolver). Separate from calib_fe so that the
# explicit engine needs neither SUNDIALS nor CHOLMOD.
find_path(CALIB_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CALIB_CHOLMOD_LIBRARY cholmod REQUIRED)

add_library(calib_fe_static STATIC static_system.cpp cholmod_linear_solver.cpp static_solver.cpp tangent_spectrum.cpp)
target_include_directories(calib_fe_static PUBLIC ${PROJECT_SOURCE_DIR} ${CALIB_CHOLMOD_INCLUDE_DIR})
target_link_libraries(calib_fe_static PUBLIC calib_fe SUNDIALS::kinsol SUNDIALS::nvecserial ${CALIB_CHOLMOD_LIBRARY})
target_compile_options(calib_fe_static PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
# File by file even with CALIB_UNITY, as calib_fe (calib/fe/CMakeLists.txt).
set_target_properties(calib_fe_static PROPERTIES UNITY_BUILD OFF)
