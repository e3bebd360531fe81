// calib fit DEF [--resume] [--out DIR] [--threads N]: run a fit definition
// (calib/fit/definition.hpp, fits/README.md) through the FE specimens, one progress line per
// iteration on stderr, outputs in the definition's output folder (params.json, report.md, SVG
// plots, LS-DYNA / Abaqus cards).
#include "calib/cli/command.hpp"
#include "calib/cli/progress.hpp"
#include "calib/fit/calibrate.hpp"
#include "calib/fit/definition.hpp"
#include "calib/fit/report.hpp"
#include "calib/io/error.hpp"
#ifdef CALIB_HAVE_MPI
#include "calib/fit/mpi_pool.hpp"
#endif

#include <fmt/core.h>

#include <memory>
#include <optional>
#include <string>

namespace calib::cli {

namespace {
struct FitArgs {
  std::string definition;
  bool resume = false;
  std::string out;
  int threads = 0;
};

// The options of `calib fit` into a.
void add_fit_options(CLI::App& app, FitArgs& a) {
  app.add_option("definition", a.definition, "fit definition JSON (fits/README.md)")->required();
  app.add_flag("--resume", a.resume, "continue an interrupted fit from <out>/checkpoint.json");
  app.add_option("--out", a.out, "output folder (default: the definition's, fits/out/<name>)");
  app.add_option("--threads", a.threads, "OpenMP threads for the simulations (0 = default)");
  app.footer(
      "Example:\n  calib fit fits/table1.json\n"
      "  calib fit fits/table1.json --resume          # continue from "
      "fits/out/table1/checkpoint.json\n"
      "  calib fit fits/table1.json --out /tmp/t1 --json --quiet");
}

// Everything in the definition (schema, bounds, specimen names and settings, the curves it
// points to) is checked before any simulation: a schema error from parse_definition or
// prepare_stages is std::invalid_argument with the JSON path ("experiments[0].weight: ...");
// it becomes an InputError naming the definition file (exit 2). Errors of a CSV it points to
// are already InputErrors naming that CSV.
template <class F> auto checked(const std::string& definition, F&& f) {
  try {
    return f();
  } catch (const io::InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw io::InputError(definition, 0, "", io::InputRule::bad_metadata, e.what());
  }
}

// The quasi-static guard refused (calib/fit/definition.hpp): exit 1 naming the experiment, the
// stage and the strain; nothing more is written.
int report_refusal(const fit::QuasiStaticError& e, const std::string& name,
                   const CommonFlags& flags) {
  const auto& f = e.flag();
  if (flags.json)
    print_json({{"ok", false},
                {"error", e.what()},
                {"quasi_static", false},
                {"experiment", f.experiment},
                {"stage", e.stage()},
                {"x_quantity", f.x_quantity},
                {"from", f.from},
                {f.x_quantity, f.from},
                {"reason", f.reason},
                {"at", f.at_solution ? "solution" : "start"}});
  else
    std::cerr << "calib fit " << name << ": " << e.what() << "\n";
  return kNotConverged;
}

// The result on stderr: totals, parameters, the guard's and identifiability's flags, Drucker.
void print_summary(const fit::FitResult& r, std::size_t files, const std::filesystem::path& out) {
  std::cerr << fmt::format(
      "calib fit {}: {} in {} iterations, cost {:.6g}, {:.1f} s, {} rejected trial points\n",
      r.name, r.converged ? "converged" : "NOT converged", r.iterations, r.cost, r.wall_s,
      r.failed_points);
  for (const auto& p : r.parameters.rows())
    std::cerr << fmt::format("  {:<15} {:.6g} {}\n", p.name, p.value, p.unit);
  for (const auto& s : r.stages) {
    for (const auto& q : s.quasi_static)
      std::cerr << "  [" << s.name << "] quasi-static guard: " << q.text() << "\n";
    for (const auto& f : s.ident.flags) std::cerr << "  [" << s.name << "] " << f << "\n";
  }
  std::cerr << "  Drucker: " << (r.drucker.stable ? "stable" : "UNSTABLE") << "\n  wrote " << files
            << " files to " << out.string() << "\n";
}

int run_fit_command(const FitArgs& a, const CommonFlags& flags) {
  fit::FitDefinition def =
      checked(a.definition, [&] { return fit::load_definition(a.definition); });
  const auto prepared =
      checked(a.definition, [&] { return fit::prepare_stages(def, fit::default_registry()); });
  if (a.threads > 0) {
    def.optimizer.threads = a.threads;
    for (auto& s : def.stages) s.optimizer.threads = a.threads;
  }
  fit::RunOptions ro;
  ro.resume = a.resume;
  // Under mpirun every rank runs the same fit (calib/fit/simulation_pool.hpp); rank 0 alone
  // reports, checkpoints and writes the outputs.
  int rank = 0, ranks = 1;
#ifdef CALIB_HAVE_MPI
  std::optional<fit::MpiPool> pool;
  pool.emplace();
  rank = pool->rank(), ranks = pool->size();
  if (ranks > 1) ro.pool = &*pool;
#endif
  CommonFlags shown = flags;
  if (rank != 0) shown = {.json = false, .quiet = true};
  ro.checkpoint = rank == 0;
  ro.progress = shown.quiet ? nullptr : &std::cerr;
  if (rank == 0 && ranks > 1 && !shown.quiet)
    std::cerr << fmt::format("calib fit {}: simulations spread over {} MPI ranks\n", def.name,
                             ranks);
  // On a terminal: a bar over the iteration budget, the per-iteration lines printed above it.
  ProgressBar bar(progress_wanted(shown), "fit " + def.name, /*eta_bound=*/true);
  std::optional<BarLineStream> lines;
  if (bar.enabled()) {
    lines.emplace(bar);
    ro.progress = &*lines;
    ro.on_progress = [&bar](double f) { bar.update(f); };
  }
  const std::filesystem::path out = a.out.empty() ? def.output_dir : std::filesystem::path(a.out);
  ro.output_dir = out;
  std::optional<fit::FitResult> result;
  try {
    result = fit::run_fit(def, prepared, ro);
  } catch (const fit::QuasiStaticError& e) {
    lines.reset();
    bar.abort();
    return rank != 0 ? kNotConverged : report_refusal(e, def.name, flags);
  }
  const fit::FitResult& r = *result;
  lines.reset();
  bar.finish();
  if (rank != 0) return r.converged ? kOk : kNotConverged;
  const auto files = fit::write_outputs(r, def, out);
  if (!flags.quiet) print_summary(r, files.size(), out);
  if (flags.json) {
    nlohmann::json j = fit::result_json(r);
    j["output_dir"] = out.string();
    j["mpi_ranks"] = ranks;
    print_json(j);
  }
  return r.converged ? kOk : kNotConverged;
}

}  // namespace

Action add_fit(CLI::App& app) {
  auto a = std::make_shared<FitArgs>();
  add_fit_options(app, *a);
  return [a](const CommonFlags& flags) { return run_fit_command(*a, flags); };
}

}  // namespace calib::cli
