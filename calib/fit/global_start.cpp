#include "calib/fit/global_start.hpp"

#include "calib/fit/latin_hypercube.hpp"
#include "calib/fit/local_fit.hpp"
#include "calib/fit/number_text.hpp"

#include <nlopt.hpp>

#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace calib::fit {
namespace {

// A local fit from each Latin-hypercube point and from z; the lowest finite cost wins.
std::vector<double> multistart(Evaluator& ev, const StageDef& sd, const std::vector<double>& z,
                               StageResult& st, const GlobalProgress& progress) {
  const GlobalOptions& g = sd.optimizer.global;
  auto starts = latin_hypercube(ev.lower(), ev.upper(), g.starts, g.seed);
  starts.insert(starts.begin(), z);  // the definition's own start competes too
  std::vector<double> best = z;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const auto& s0 : starts) {
    const LocalOutcome lo =
        local_fit(ev, s0, sd.optimizer, sd.optimizer.initial_trust_region_radius,
                  sd.optimizer.max_iterations, {});
    GlobalStart gs{physical(ev, s0), physical(ev, lo.z), lo.cost,
                   !lo.failed && std::isfinite(lo.cost)};
    st.global_starts.push_back(gs);
    if (gs.ok && lo.cost < best_cost) best_cost = lo.cost, best = lo.z;
    if (progress.out)
      *progress.out << "[" << sd.name << "] multistart " << st.global_starts.size() << "/"
                    << starts.size() << " cost " << fmt_num(lo.cost) << "  elapsed "
                    << fmt_num(seconds_since(progress.t0)) << " s\n";
  }
  return best;
}

// NLopt's derivative-free algorithm g.method on the cost from z, at most g.max_evaluations.
std::vector<double> nlopt_start(Evaluator& ev, const StageDef& sd, const std::vector<double>& z,
                                StageResult& st, const GlobalProgress& progress) {
  const GlobalOptions& g = sd.optimizer.global;
  nlopt::opt no(static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(g.method.c_str())),
                static_cast<unsigned>(ev.nfree()));
  no.set_lower_bounds(ev.lower());
  no.set_upper_bounds(ev.upper());
  no.set_maxeval(g.max_evaluations);
  struct Ctx {
    Evaluator* ev;
  } ctx{&ev};
  no.set_min_objective(
      [](unsigned n, const double* x, double*, void* data) {
        auto* c = static_cast<Ctx*>(data);
        const auto v = c->ev->cost(std::vector<double>(x, x + n));
        return v ? *v : 1e300;  // failed run: worst possible value
      },
      &ctx);
  if (g.method.rfind("GN_", 0) == 0 || g.method.rfind("GD_", 0) == 0) no.set_population(0);
  // NLopt's stochastic methods seed from the clock unless told (NLopt reference,
  // "Pseudorandom numbers"): the definition's seed makes a fit repeatable, and every MPI rank
  // take the same path (simulation_pool.hpp).
  nlopt::srand(static_cast<unsigned long>(g.seed));
  std::vector<double> x = z;
  double fmin = 0.0;
  try {
    no.optimize(x, fmin);
  } catch (const nlopt::roundoff_limited&) {
  } catch (const std::runtime_error& e) {
    if (progress.out)
      *progress.out << "[" << sd.name << "] NLopt " << g.method << ": " << e.what() << "\n";
  }
  st.global_starts.push_back({physical(ev, z), physical(ev, x), fmin, fmin < 1e299});
  if (progress.out)
    *progress.out << "[" << sd.name << "] NLopt " << g.method << " " << no.get_numevals()
                  << " evaluations, cost " << fmt_num(fmin) << "\n";
  return fmin < 1e299 ? x : z;
}

}  // namespace

std::vector<double> global_start(Evaluator& ev, const StageDef& sd, std::vector<double> z,
                                 StageResult& st, const GlobalProgress& progress) {
  for (int j = 0; j < ev.nfree(); ++j)
    if (!(ev.lower()[j] > -1e299 && ev.upper()[j] < 1e299))
      throw std::invalid_argument("stage '" + sd.name +
                                  "': global start needs finite bounds on every free parameter");
  if (sd.optimizer.global.method == "multistart") return multistart(ev, sd, z, st, progress);
  return nlopt_start(ev, sd, z, st, progress);
}

}  // namespace calib::fit
