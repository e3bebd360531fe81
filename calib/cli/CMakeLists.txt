# calib/cli: the `calib` executable and its subcommands (one file each).
# The subcommands that do not depend on MPI are compiled once, as an object library shared by
# `calib` and, with -DCALIB_MPI=ON, `calib-mpi`; main.cpp (the MPI session) and cmd_fit.cpp (the
# MPI pool) are compiled for each (they test CALIB_HAVE_MPI, defined by calib_fit_mpi).
add_library(calib_cli_commands OBJECT cmd_fit_curve.cpp cmd_fit_history.cpp cmd_drucker.cpp cmd_export.cpp cmd_export_deck.cpp cmd_simulate.cpp
                                      cmd_make_synthetic.cpp cmd_scale_cords.cpp cmd_validate.cpp
                                      progress.cpp)  # the progress bar of simulate / fit / validate; tests/cli compiles it on its own
target_link_libraries(calib_cli_commands PUBLIC calib_fit calib_decks calib_validation calib_synthetic calib_specimens calib_io CLI11::CLI11 fmt::fmt
                      nlohmann_json::nlohmann_json glog::glog)  # main() quiets Ceres's logger (main.cpp); found with Ceres

add_executable(calib main.cpp cmd_fit.cpp)
target_link_libraries(calib PRIVATE calib_cli_commands)

# calib-mpi: `mpirun -np N calib-mpi fit DEF.json` spreads the simulations of each batch over the
# ranks (calib/fit/mpi_pool.hpp); run without mpirun it is the serial calib.
if(CALIB_MPI)
  add_executable(calib_mpi main.cpp cmd_fit.cpp)
  set_target_properties(calib_mpi PROPERTIES OUTPUT_NAME calib-mpi)
  target_link_libraries(calib_mpi PRIVATE calib_cli_commands calib_fit_mpi)
endif()

# CLI11 2.1 is header-only (about 12 s per translation unit at -O3) and every command includes it
# through command.hpp: it is precompiled once for the commands and reused by both executables.
if(CALIB_PCH)
  target_precompile_headers(calib_cli_commands PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <fmt/core.h>)
  target_precompile_headers(calib REUSE_FROM calib_cli_commands)
  if(CALIB_MPI)
    target_precompile_headers(calib_mpi REUSE_FROM calib_cli_commands)
  endif()
endif()
