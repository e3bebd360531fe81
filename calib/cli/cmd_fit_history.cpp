// calib fit-curve --definition: a law with Prony terms fitted to measured histories at the
// material point (calib/fit/history_fit.hpp).
#include "calib/cli/cmd_fit_history.hpp"

#include "calib/fit/history_definition.hpp"
#include "calib/fit/history_fit.hpp"
#include "calib/fit/history_report.hpp"
#include "models/rubber_law.hpp"

#include <fmt/core.h>

#include <iostream>

namespace calib::cli {

int run_history_definition(const std::string& definition, const std::string& out_dir,
                           const CommonFlags& flags) {
  fit::HistoryDefinition d = fit::load_history_definition(definition);
  std::string command = "calib fit-curve --definition " + definition;
  if (!out_dir.empty()) {
    d.output_dir = out_dir;
    command += " --out-dir " + out_dir;
  }
  if (!flags.quiet) {
    std::size_t points = 0;
    for (const auto& c : d.curves) points += c.stress.size();
    fmt::print(stderr, "fit-curve: {} ({} with {} Prony terms), {} curves, {} points, {} free\n",
               d.name, models::to_string(d.material.form), d.material.prony_terms, d.curves.size(),
               points, d.parameters.free_names().size());
    d.optimizer.progress = &std::cerr;
  }
  const fit::HistoryFitResult r =
      fit::fit_histories(d.curves, d.material, d.parameters, d.optimizer);
  const auto files = fit::write_history_report(d.output_dir, d, r, command);
  if (flags.json) {
    print_json(fit::history_result_json(d, r, command));
  } else if (!flags.quiet) {
    fmt::print("fit-curve --definition {}: Ceres {} after {} iterations, cost {:.6g}, {:.1f} s\n",
               definition, r.termination, r.iterations, r.cost, r.seconds);
    const auto free = r.table.free_names();
    for (std::size_t k = 0; k < free.size(); ++k)
      fmt::print("  {:<16} {:>12.6g} {:<3} 95 % [{:.6g}, {:.6g}]{}\n", free[k],
                 r.table.at(free[k]).value, r.table.at(free[k]).unit, r.ident.ci_low[k],
                 r.ident.ci_high[k], r.at_bound[k] ? "  (at a bound)" : "");
    for (std::size_t i = 0; i < d.curves.size(); ++i)
      fmt::print("  {:<45} R^2 = {:.4f}  rms = {:.3g} kPa\n", d.curves[i].label, r.stats[i].r2,
                 r.stats[i].rms * 1e3);
    fmt::print("  written: {}\n", (d.output_dir / "report.md").string());
  }
  (void)files;
  return r.converged ? kOk : kNotConverged;
}

}  // namespace calib::cli
