#include "calib/fit/quasi_static_guard.hpp"

#include "calib/fit/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace calib::fit {
namespace {

using nlohmann::json;

QuasiStaticFlag guard_flag(const PreparedExperiment& ex, double until, const std::string& reason,
                           bool at_solution) {
  QuasiStaticFlag f;
  f.experiment = ex.name;
  f.reason = reason;
  f.x_quantity = ex.x_quantity;
  f.from = until;
  f.from_file = until + (ex.x_file.front() -
                         ex.x.front());  // strain <-> stretch: a constant offset (prepare_stages)
  f.x_name = ex.x_name;
  f.points_total = ex.x.size();
  f.points_dropped = static_cast<std::size_t>(
      std::count_if(ex.x.begin(), ex.x.end(), [&](double x) { return x >= until; }));
  f.at_solution = at_solution;
  return f;
}

// Keeps the points of p before `until` (abscissa in the specimen's quantity).
void drop_points_from(PreparedExperiment& p, double until) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (p.x[i] < until)
      p.x_file[n] = p.x_file[i], p.x[n] = p.x[i], p.y[n] = p.y[i], p.w[n] = p.w[i], ++n;
  p.x_file.resize(n), p.x.resize(n), p.y.resize(n), p.w.resize(n);
}

}  // namespace

std::string QuasiStaticFlag::text() const {
  const std::string at =
      x_quantity + " " + fmt_num(from) +
      (x_name != x_quantity ? " (" + x_name + " " + fmt_num(from_file) + ")" : "");
  std::string s = experiment + ": the simulated run is not quasi-static from " + at + " (" +
                  reason + ") at the stage's " + (at_solution ? "solution" : "start");
  if (at_solution)
    s += "; " + std::to_string(points_dropped) + " of the " + std::to_string(points_total) +
         " points fitted lie at or past it and were fitted anyway (narrow \"range\" or re-run from "
         "here to drop them)";
  else
    s += ": " + std::to_string(points_dropped) + " of " + std::to_string(points_total) +
         " measured points (" + x_quantity + " >= " + fmt_num(from) + ") dropped from this stage";
  return s;
}

QuasiStaticError::QuasiStaticError(std::string stage, QuasiStaticFlag flag)
    : std::runtime_error(
          "experiment '" + flag.experiment + "', stage '" + stage +
          "': the simulated run is not quasi-static from " + flag.x_quantity + " " +
          fmt_num(flag.from) + " (" + flag.reason + ") at the stage's " +
          (flag.at_solution ? "solution" : "start parameters") + "; " +
          std::to_string(flag.points_dropped) + " of " + std::to_string(flag.points_total) +
          " measured points lie at or past it" +
          (flag.points_total - flag.points_dropped < 2 ? " (fewer than 2 would be left)" : "") +
          ". The fit does not fit them: set \"quasi_static\": \"valid_range\" (the experiment's or "
          "the definition's "
          "key, fits/README.md) to fit only the points before it, or change the loading or "
          "\"range\""),
      stage_(std::move(stage)),
      flag_(std::move(flag)) {}

json guard_json(const GuardVerdicts& g) {
  json u = json::array();
  for (double v : g.until) u.push_back(std::isfinite(v) ? json(v) : json(nullptr));
  return {{"until", u}, {"reason", g.reason}};
}

GuardVerdicts guard_from(const json& j) {
  GuardVerdicts g;
  for (const auto& v : j.at("until"))
    g.until.push_back(v.is_null() ? std::numeric_limits<double>::infinity() : v.get<double>());
  g.reason = j.at("reason").get<std::vector<std::string>>();
  return g;
}

GuardVerdicts judge_at(Evaluator& ev, const std::vector<double>& z) {
  GuardVerdicts g;
  for (std::size_t e = 0; e < ev.experiments(); ++e) {
    auto [u, r] = ev.quasi_static(e, z);
    g.until.push_back(u);
    g.reason.push_back(std::move(r));
  }
  return g;
}

std::vector<QuasiStaticFlag> apply_guard(const std::string& stage,
                                         std::vector<PreparedExperiment>& ex,
                                         const GuardVerdicts& g) {
  std::vector<QuasiStaticFlag> flags;
  for (std::size_t e = 0; e < ex.size(); ++e) {
    QuasiStaticFlag f = guard_flag(ex[e], g.until[e], g.reason[e], false);
    if (f.points_dropped == 0) continue;
    if (ex[e].quasi_static == ExperimentDef::QuasiStatic::stop) throw QuasiStaticError(stage, f);
    if (f.points_total - f.points_dropped < 2) throw QuasiStaticError(stage, f);
    drop_points_from(ex[e], g.until[e]);
    flags.push_back(std::move(f));
  }
  return flags;
}

void check_solution(StageResult& st, const std::vector<PreparedExperiment>& ex,
                    const GuardVerdicts& g) {
  for (std::size_t e = 0; e < ex.size(); ++e) {
    QuasiStaticFlag f = guard_flag(ex[e], g.until[e], g.reason[e], true);
    if (f.points_dropped == 0) continue;
    if (ex[e].quasi_static == ExperimentDef::QuasiStatic::stop) throw QuasiStaticError(st.name, f);
    st.quasi_static.push_back(std::move(f));
  }
}

}  // namespace calib::fit
