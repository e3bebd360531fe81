#include "calib/fit/rate_split.hpp"

#include "models/prony.hpp"
#include "specimens/specimen.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <array>
#include <exception>
#include <stdexcept>

namespace calib::fit {
namespace {

// The mean of column y over x in [at - half, at + half] (41 samples of the interpolated curve):
// the gas gun's load oscillates with the stress waves in the prism (e.g. 9.6, 1.1, 5.4, 11.0 kN
// at 3.0, 3.5, 4.1, 4.6 mm on the rate set), so a single displacement would measure the phase
// of the wave, not the load.
double window_mean(const specimens::Curve& c, const char* x, const char* y, double at,
                   double half) {
  constexpr int kSamples = 41;
  double sum = 0.0;
  for (int i = 0; i < kSamples; ++i)
    sum += c.interpolate(x, y, at - half + 2.0 * half * i / (kSamples - 1));
  return sum / kSamples;
}

}  // namespace

RateSplit impact_rate_split(const models::MaterialSet& m, const std::vector<double>& displacements,
                            int threads) {
  using specimens::Setup;
  using specimens::Test;
  RateSplit out;
  const models::MaterialSet relaxed = models::long_term_material(m);
  // Runs: 0 static prism (long-term), 1/2 drop hammer long-term/Prony, 3/4 gas gun.
  struct Run {
    Test test;
    const models::MaterialSet* material;
  };
  const std::array<Run, 5> runs{{{Test::compression_prism, &relaxed},
                                 {Test::drop_hammer, &relaxed},
                                 {Test::drop_hammer, &m},
                                 {Test::gas_gun, &relaxed},
                                 {Test::gas_gun, &m}}};
  std::array<specimens::Result, 5> res;
  std::array<std::string, 5> err;
  const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(nt)
  for (int k = 0; k < 5; ++k) {
    try {
      Setup s = Setup::fast(runs[k].test);
      s.output_points = 401;
      res[k] = specimens::simulate(*runs[k].material, s);
    } catch (const std::exception& e) {
      err[k] = std::string(specimens::to_string(runs[k].test)) + ": " + e.what();
    }
  }
  for (const auto& e : err)
    if (!e.empty()) {
      out.error = e;
      return out;
    }
  const specimens::Result& st = res[0];
  if (!st.stats.verdict.quasi_static) {
    out.error = "the static prism run is not quasi-static from strain " +
                std::to_string(st.stats.verdict.lost_at_strain);
    return out;
  }
  out.static_steps = st.stats.steps;
  out.static_wall_s = st.stats.wall_seconds;
  const double height = Setup::fast(Test::compression_prism).lz;  // mm
  for (int i = 0; i < 2; ++i) {
    const specimens::Result& el = res[1 + 2 * i];
    const specimens::Result& vi = res[2 + 2 * i];
    RateSplitTest t;
    t.test = specimens::to_string(runs[1 + 2 * i].test);
    t.speed = Setup::fast(runs[1 + 2 * i].test).speed;
    t.steps_elastic = el.stats.steps, t.steps_viscous = vi.stats.steps;
    t.wall_elastic_s = el.stats.wall_seconds, t.wall_viscous_s = vi.stats.wall_seconds;
    for (double d : displacements) {
      RateSplitRow r;
      r.displacement = d;
      // Nominal stress (MPa) times the initial area (mm^2) is N; impacts record kN.
      r.static_kN = window_mean(st.curve, "strain", "stress", d / height, kWindow / height) *
                    st.stats.area0 * 1e-3;
      r.elastic_kN = window_mean(el.curve, "displacement", "load", d, kWindow);
      r.viscous_kN = window_mean(vi.curve, "displacement", "load", d, kWindow);
      r.inertia_pct = 100.0 * (r.elastic_kN - r.static_kN) / r.static_kN;
      r.rate_pct = 100.0 * (r.viscous_kN - r.elastic_kN) / r.static_kN;
      t.rows.push_back(r);
    }
    out.tests.push_back(std::move(t));
  }
  return out;
}

std::string rate_split_markdown(const RateSplit& rs) {
  std::string md = "## Impact load: static, inertia and rate\n\n";
  if (!rs.error.empty()) return md + "Not computed: " + rs.error + ".\n\n";
  md +=
      "At equal impactor displacement d (each load the mean over d +- 1 mm: the gas gun's load "
      "oscillates with the stress waves): F_s the compression prism loaded quasi-statically with "
      "the long-term material; F_e the impact run with the long-term (rate-independent) law; F_v "
      "the impact run with the Prony terms. inertia = (F_e - F_s) / F_s, rate = (F_v - F_e) / "
      "F_s, so F_v / F_s = 1 + inertia + rate (calib/fit/rate_split.hpp says why the long-term "
      "law is the reference).\n\n"
      "| test | d (mm) | F_s (kN) | F_e (kN) | F_v (kN) | inertia (% of F_s) | rate (% of F_s) | "
      "rate share of the excess |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& t : rs.tests)
    for (const auto& r : t.rows) {
      const double excess = r.inertia_pct + r.rate_pct;
      md += fmt::format(
          "| {} ({:g} m/s) | {:g} | {:.4g} | {:.4g} | {:.4g} | {:.3g} | {:.3g} | {} |\n", t.test,
          t.speed, r.displacement, r.static_kN, r.elastic_kN, r.viscous_kN, r.inertia_pct,
          r.rate_pct,
          excess != 0.0 ? fmt::format("{:.3g} %", 100.0 * r.rate_pct / excess)
                        : std::string("n/a"));
    }
  md += fmt::format("\nCost (steps, run wall time): static prism {}, {:.3g} s", rs.static_steps,
                    rs.static_wall_s);
  for (const auto& t : rs.tests)
    md += fmt::format("; {} with the Prony terms {}, {:.3g} s, with the long-term law {}, {:.3g} s",
                      t.test, t.steps_viscous, t.wall_viscous_s, t.steps_elastic, t.wall_elastic_s);
  return md + ".\n\n";
}

nlohmann::json rate_split_json(const RateSplit& rs) {
  if (!rs.error.empty()) return {{"error", rs.error}};
  nlohmann::json tests = nlohmann::json::array();
  for (const auto& t : rs.tests) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : t.rows)
      rows.push_back({{"displacement_mm", r.displacement},
                      {"static_kN", r.static_kN},
                      {"elastic_kN", r.elastic_kN},
                      {"viscous_kN", r.viscous_kN},
                      {"inertia_pct_of_static", r.inertia_pct},
                      {"rate_pct_of_static", r.rate_pct}});
    tests.push_back({{"test", t.test},
                     {"speed_m_per_s", t.speed},
                     {"rows", rows},
                     {"steps_viscous", t.steps_viscous},
                     {"steps_elastic", t.steps_elastic},
                     {"wall_viscous_s", t.wall_viscous_s},
                     {"wall_elastic_s", t.wall_elastic_s}});
  }
  return {{"tests", tests}, {"static_steps", rs.static_steps}, {"static_wall_s", rs.static_wall_s}};
}

}  // namespace calib::fit
