# calib/fit: parameters, residuals and fits. The direct (closed-form) curve fits (curve_fit.cpp)
# and the FE-specimen calibration framework.
add_library(calib_fit STATIC curve_fit.cpp
  # the material-point fit of measured histories (history_fit.hpp)
  history_fit.cpp history_definition.cpp history_report.cpp
  parameters.cpp definition.cpp registry.cpp report.cpp plot.cpp svg.cpp png.cpp
  # the calibration loop (calibrate.hpp), one concept per file
  calibrate.cpp prepare_stages.cpp evaluator.cpp local_fit.cpp global_start.cpp
  latin_hypercube.cpp student_t.cpp identifiability.cpp quasi_static_guard.cpp
  stage_statistics.cpp checkpoint.cpp result_json.cpp rate_split.cpp)
target_include_directories(calib_fit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(calib_fit PUBLIC calib_models Ceres::ceres calib_specimens calib_io NLopt::nlopt
  nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
# PNG plots beside the SVGs (png.cpp): cairo from Debian's libcairo2-dev, found through pkg-config
# as its Debian package ships no CMake config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(calib_fit PUBLIC PkgConfig::CAIRO)
# Where the simulations of a batch run (simulation_pool.hpp): here, or over MPI ranks with
# -DCALIB_MPI=ON (mpi_pool.hpp; OpenMPI from Debian).
target_sources(calib_fit PRIVATE simulation_pool.cpp)
# The MPI pool is a library of its own beside calib_fit, not a variant of it: nothing else in
# calib_fit depends on MPI, so one tree builds both the serial calib and calib-mpi (calib/cli)
# and the MPI build costs three more objects instead of a second tree.
if(CALIB_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(calib_fit_mpi STATIC mpi_pool.cpp)
  target_link_libraries(calib_fit_mpi PUBLIC calib_fit MPI::MPI_CXX)
  target_compile_definitions(calib_fit_mpi PUBLIC CALIB_HAVE_MPI=1)
endif()

# Ceres, nlohmann::json and Eigen are the heavy headers of this room: precompiled once for it.
if(CALIB_PCH)
  target_precompile_headers(calib_fit PRIVATE <ceres/ceres.h> <nlohmann/json.hpp> <Eigen/Dense>)
endif()
