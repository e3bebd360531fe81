// result_json (calibrate.hpp): the --json object of calib fit - the fitted parameters, the
// totals, one object per stage with its experiments' statistics and the quasi-static guard's
// findings, the standard errors and every flag.
#include "calib/fit/calibrate.hpp"

#include <cmath>

namespace calib::fit {
namespace {

using nlohmann::json;

json quasi_static_json(const QuasiStaticFlag& q) {
  return {{"experiment", q.experiment},
          {"x_quantity", q.x_quantity},
          {"from", q.from},
          {"x_name", q.x_name},
          {"from_file", q.from_file},
          {"points_dropped", q.at_solution ? 0 : q.points_dropped},
          {"points_past", q.points_dropped},
          {"points_total", q.points_total},
          {"reason", q.reason},
          {"at", q.at_solution ? "solution" : "start"}};
}

// One stage's object; its guard findings are also appended to `flags`.
json stage_result_json(const StageResult& s, json& flags) {
  json sj{{"name", s.name},
          {"free", s.free},
          {"cost", s.cost},
          {"initial_cost", s.initial_cost},
          {"iterations", s.iterations},
          {"converged", s.converged},
          {"failed_points", s.failed_points},
          {"fd_shrinks", s.fd_shrinks},
          {"jacobian_restarts", s.jacobian_restarts},
          {"simulations", s.simulations},
          {"wall_s", s.wall_s}};
  json ex = json::array();
  for (const auto& f : s.fits)
    ex.push_back({{"name", f.name},
                  {"rms", f.rms},
                  {"r2", f.r2},
                  {"weighting", f.weighting},
                  {"weighted_rms", f.weighted_rms}});
  sj["experiments"] = ex;
  json qs = json::array();
  for (const auto& q : s.quasi_static) {
    qs.push_back(quasi_static_json(q));
    flags.push_back(s.name + ": quasi-static guard: " + q.text());
  }
  sj["quasi_static_dropped"] = qs;
  return sj;
}

// A stage's experiment views (identifiability.hpp), NaN as null.
json views_json(const StageResult& s) {
  const auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json sight = json::object(), without = json::array();
  for (std::size_t e = 0; e < s.views.experiments.size(); ++e) {
    json row = json::object();
    for (std::size_t j = 0; j < s.ident.names.size() && j < s.views.sight[e].size(); ++j)
      row[s.ident.names[j]] = num(s.views.sight[e][j]);
    sight[s.views.experiments[e]] = row;
  }
  for (const auto& lo : s.views.without) {
    json hw = json::object();
    for (std::size_t j = 0; j < s.ident.names.size() && j < lo.halfwidth_pct.size(); ++j)
      hw[s.ident.names[j]] = num(lo.halfwidth_pct[j]);
    without.push_back(
        {{"rows", lo.label}, {"condition", num(lo.condition)}, {"ci95_halfwidth_pct", hw}});
  }
  return {
      {"condition", num(s.ident.condition)}, {"sight_pct_per_pct", sight}, {"left_out", without}};
}

}  // namespace

json result_json(const FitResult& r) {
  json j;
  for (const auto& p : r.parameters.rows()) j[p.name] = p.value;
  j["name"] = r.name;
  j["cost"] = r.cost;
  j["iterations"] = r.iterations;
  j["wall_s"] = r.wall_s;
  j["converged"] = r.converged;
  j["interrupted"] = r.interrupted;
  j["failed_points"] = r.failed_points;
  j["drucker_stable"] = r.drucker.stable;
  if (r.drucker_long_term) j["drucker_long_term_stable"] = r.drucker_long_term->stable;
  if (r.rate_split) j["rate_split"] = rate_split_json(*r.rate_split);
  json stages = json::array(), flags = json::array(), se = json::object();
  for (const auto& s : r.stages) {
    stages.push_back(stage_result_json(s, flags));
    if (r.rate_split && !s.ident.names.empty()) stages.back()["identifiability"] = views_json(s);
    for (const auto& f : s.ident.flags) flags.push_back(s.name + ": " + f);
    for (std::size_t i = 0; i < s.ident.names.size() && i < s.ident.std_error.size(); ++i) {
      const double v = s.ident.std_error[i];
      se[s.ident.names[i]] = std::isfinite(v) ? json(v) : json(nullptr);
    }
  }
  j["stages"] = stages;
  j["flags"] = flags;
  j["std_errors"] = se;
  return j;
}

}  // namespace calib::fit
