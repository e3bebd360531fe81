// The `calib` executable (and, built with CALIB_HAVE_MPI, `calib-mpi`): subcommands registered in
// command.hpp, shared flags, exit codes.
#include "calib/cli/command.hpp"
#include "calib/io/error.hpp"

#ifdef CALIB_HAVE_MPI
#include "calib/fit/mpi_pool.hpp"
#include <mpi.h>
#endif

#include <glog/logging.h>

#include <exception>
#include <stdexcept>
#include <utility>
#include <vector>

namespace {
// Runs the subcommand; `threw` tells whether it ended in an exception (a normal "did not
// converge" result is exit code 1 without one).
int run(int argc, char** argv, bool& threw);
}  // namespace

int main(int argc, char** argv) {
  // Ceres logs through glog: a failed evaluation printed "Terminating: Residual and Jacobian
  // evaluation failed" (and glog's "Logging before InitGoogleLogging" warning) on stderr in the
  // middle of the progress lines. calib reports that outcome itself (the stage's message in the
  // report and --json), so glog keeps FATAL only, to stderr, and never writes log files.
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_FATAL;
  google::InitGoogleLogging(argv[0]);
#ifdef CALIB_HAVE_MPI
  // One MPI session per process (mpirun or singleton). A failing rank must not leave the others
  // waiting in a collective: under mpirun any non-zero exit aborts the whole job, naming it.
  calib::fit::MpiSession mpi(argc, argv);
  bool threw = false;
  const int rc = run(argc, argv, threw);
  if (threw && mpi.size() > 1) {
    std::cerr << "calib: rank " << mpi.rank() << " of " << mpi.size()
              << " stops the MPI job (exit code " << rc << ")\n";
    MPI_Abort(MPI_COMM_WORLD, rc);
  }
  return rc;
#else
  bool threw = false;
  return run(argc, argv, threw);
#endif
}

namespace {
int run(int argc, char** argv, bool& threw) {
  using namespace calib::cli;
  CLI::App app{"calib: calibrate Mooney-Rivlin + cord tyre-rubber models for explicit crash codes"};
  app.require_subcommand(1);
  CommonFlags flags;

  struct Entry {
    CLI::App* sub;
    Action action;
  };
  std::vector<Entry> entries;
  auto reg = [&](const char* name, const char* help, Action (*add)(CLI::App&)) {
    CLI::App* sub = app.add_subcommand(name, help);
    sub->add_flag("--json", flags.json, "print the result as one JSON object on stdout");
    sub->add_flag("--quiet,-q", flags.quiet, "no progress or report text on stderr");
    entries.push_back({sub, add(*sub)});
  };
  reg("fit-curve", "fit Mooney-Rivlin A1, A2 directly to homogeneous stress-stretch curves",
      add_fit_curve);
  reg("drucker", "Drucker stability of Mooney-Rivlin constants in the six Abaqus modes",
      add_drucker);
  reg("export", "write LS-DYNA keyword and Abaqus/CalculiX material cards", add_export);
  reg("export-deck",
      "write a virtual test as a runnable LS-DYNA / CalculiX deck with the calibrated material",
      add_export_deck);
  reg("fit", "calibrate A1, A2 and the cords against FE models of the tests (fit definition JSON)",
      add_fit);
  reg("scale-cords",
      "coarse-mesh cord scaling of [KM07] Eq. 6: beta, scaled cord area and diameter",
      add_scale_cords);
  reg("validate", "the paper's validation: tyre ribbon on a clamped aluminium plate, side by side",
      add_validate);
  reg("simulate", "run one of the paper's virtual tests and write the curve it measures",
      add_simulate);
  reg("make-synthetic",
      "regenerate experiments/tyre_synthetic/ from Table 1 (synthetic, seeded noise)",
      add_make_synthetic);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }

  for (const auto& e : entries) {
    if (!e.sub->parsed()) continue;
    try {
      return e.action(flags);
    } catch (const calib::io::InputError& err) {
      std::cerr << "calib " << e.sub->get_name() << ": " << err.what() << "\n";
      threw = true;
      return kBadInput;
    } catch (const std::invalid_argument& err) {
      std::cerr << "calib " << e.sub->get_name() << ": " << err.what() << "\n";
      threw = true;
      return kBadInput;
    } catch (const std::exception& err) {
      std::cerr << "calib " << e.sub->get_name() << ": failed: " << err.what() << "\n";
      threw = true;
      return kNotConverged;
    }
  }
  return kBadInput;
}
}  // namespace
