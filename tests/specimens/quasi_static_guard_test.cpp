// The quasi-static verdict of a virtual test (specimens::judge_quasi_static, RunStats::verdict):
// the criteria on made-up curves (instant), a deliberately dynamic tension_x run flagged at a
// strain where its curve is measurably off the quasi-static one, and Setup::fast runs that stay
// quasi-static (no false alarms). The margins of the 2 % limits are printed.
#include "models/homogeneous.hpp"
#include "models/mooney_rivlin.hpp"
#include "specimens/specimen.hpp"
#include "synthetic/synthetic.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using namespace calib::specimens;

namespace {

const Result& guard_run(const std::string& key, const Setup& s,
                        calib::models::MaterialSet m = table1_material()) {
  static std::map<std::string, Result> cache;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  Result r = simulate(m, s);
  const auto& v = r.stats.verdict;
  std::printf("[guard] %-34s KE/IE excess max %.4g (limit %.3g: margin %.3gx), quasi-static %s",
              key.c_str(), r.stats.kinetic_internal_max, QuasiStaticLimits{}.kinetic_internal,
              QuasiStaticLimits{}.kinetic_internal / r.stats.kinetic_internal_max,
              v.quasi_static ? "yes" : "NO");
  if (!v.quasi_static)
    std::printf(" from strain %.4g (%s: %s)", v.lost_at_strain, to_string(v.reason),
                v.detail.c_str());
  std::printf(", wall %.2f s\n", r.stats.wall_seconds);
  return cache.emplace(key, std::move(r)).first->second;
}

// Largest fall of the nominal stress below its running peak, from 10 % of the run's strain on
// (the load-drop criterion's measure), as a fraction of the peak.
double largest_drop(const Curve& c) {
  const auto& e = c.column("strain").values;
  const auto& s = c.column("stress").values;
  double peak = 0, worst = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e[i] >= 0.1 * e.back() && peak > 0) worst = std::max(worst, 1.0 - s[i] / peak);
    peak = std::max(peak, s[i]);
  }
  return worst;
}

}  // namespace

TEST_CASE("judge_quasi_static trips at the first output point past each limit",
          "[specimens][quasi_static]") {
  // A rising curve sampled at 81 points to 50 % strain.
  std::vector<double> e, s, ke;
  for (int i = 0; i <= 80; ++i) {
    e.push_back(0.5 * i / 80.0);
    s.push_back(10.0 * e.back() + 5.0 * e.back() * e.back());
    ke.push_back(0.005);
  }
  const double max_strain = 0.5;
  CHECK(judge_quasi_static(e, s, ke, max_strain).quasi_static);
  // Alternating wiggles of 1 % of the value (an explicit curve's are ~1e-4): no false alarm,
  // since the criterion measures against the running peak.
  {
    auto w = s;
    for (std::size_t i = 0; i < w.size(); ++i) w[i] *= 1.0 + (i % 2 ? 0.005 : -0.005);
    CHECK(judge_quasi_static(e, w, ke, max_strain).quasi_static);
  }
  // A fall: from point 60 the stress decreases by 1 % of its peak per point; the criterion
  // (2 % below the peak) trips at the first point 2 % down: point 63 (3 %; point 62 is 2 % to
  // rounding, not below it).
  {
    auto f = s;
    for (std::size_t i = 61; i < f.size(); ++i)
      f[i] = s[60] * (1.0 - 0.01 * static_cast<double>(i - 60));
    const auto v = judge_quasi_static(e, f, ke, max_strain);
    CHECK_FALSE(v.quasi_static);
    CHECK(v.reason == QuasiStaticLoss::load_drop);
    CHECK(v.lost_at_strain == e[63]);
  }
  // A dip of 5 % at one point, back above the peak at the next (contact chatter): not a fall.
  {
    auto f = s;
    f[50] = 0.95 * f[49];
    CHECK(judge_quasi_static(e, f, ke, max_strain).quasi_static);
  }
  // A fall at the last point is judged on what there is.
  {
    auto f = s;
    f.back() = 0.9 * f[79];
    const auto v = judge_quasi_static(e, f, ke, max_strain);
    CHECK(v.reason == QuasiStaticLoss::load_drop);
    CHECK(v.lost_at_strain == e.back());
  }
  // The same fall inside the first 10 % of the run (the ramp's transient) is not judged.
  {
    auto f = s;
    for (std::size_t i = 4; i <= 7; ++i)
      f[i] = 0.5 * s[3];  // points 4-7 of 80: strain < 10 % of the run's
    CHECK(judge_quasi_static(e, f, ke, max_strain).quasi_static);
  }
  // Kinetic energy above 2 % at point 40, a load drop later: the verdict names the first.
  {
    auto k = ke;
    k[40] = 0.021;
    auto f = s;
    for (std::size_t i = 70; i < f.size(); ++i) f[i] = 0.5 * s[69];
    const auto v = judge_quasi_static(e, f, k, max_strain);
    CHECK(v.reason == QuasiStaticLoss::kinetic_energy);
    CHECK(v.lost_at_strain == e[40]);
  }
  // lose() keeps the earliest loss whatever the order it is told.
  QuasiStaticVerdict v;
  v.lose(QuasiStaticLoss::load_drop, 0.4, "later");
  v.lose(QuasiStaticLoss::tangent_indefinite, 0.3, "earlier");
  v.lose(QuasiStaticLoss::newton_failure, 0.35, "between");
  CHECK(v.reason == QuasiStaticLoss::tangent_indefinite);
  CHECK(v.lost_at_strain == 0.3);
}

// tension_x pulled at 20 m/s with a 0.02 ms ramp (Setup::fast: 5 m/s, a ramp of 4 bar-wave
// transits): the grips' inertia and the stress wave make the curve dynamic. Independent check of
// the verdict: at the strain it names, the curve is off the quasi-static one (Setup::fast's, itself
// within 2 % of 0.5 m/s, specimen.cpp) by more than 2 %.
TEST_CASE(
    "tension_x at 20 m/s with a short ramp is flagged where its curve leaves the quasi-static one",
    "[specimens][quasi_static]") {
  Setup bad = Setup::fast(Test::tension_x);
  bad.speed = 20.0, bad.ramp_time = 0.02, bad.max_strain = 0.2, bad.output_points = 41;
  const Result& r = guard_run("tension_x 20 m/s, 0.02 ms ramp", bad);
  const auto& v = r.stats.verdict;
  REQUIRE_FALSE(v.quasi_static);
  CHECK(v.reason == QuasiStaticLoss::kinetic_energy);
  // The check window opens at 10 % of the run (2 % strain); the first output point past it.
  CHECK(v.lost_at_strain >= 0.02);
  CHECK(v.lost_at_strain < 0.03);
  // The quasi-static reference is the full Setup::fast run (the same run as the no-false-alarm
  // case below): cut to 20 % its check window would open at 2 % strain, inside the ramp's
  // transient (KE/IE 0.018 measured there, against 0.0086 over 4-40 %).
  const Result& q = guard_run("tension_x fast", Setup::fast(Test::tension_x));
  REQUIRE(q.stats.verdict.quasi_static);
  const double off = r.curve.interpolate("strain", "stress", v.lost_at_strain) /
                         q.curve.interpolate("strain", "stress", v.lost_at_strain) -
                     1.0;
  std::printf(
      "tension_x 20 m/s: stress %.4g against the quasi-static curve at strain %.4g (%+.2f %%)\n",
      r.curve.interpolate("strain", "stress", v.lost_at_strain), v.lost_at_strain, 100 * off);
  CHECK(std::abs(off) > 0.02);
}

// No false alarms: normal Setup::fast runs, the Table 1 material, full strain range. tension_x
// has the smallest margin (KE/IE 0.0086 against 0.02); the other three are 10-12x below the
// limit and take 10-30 s each on a busy 2-core machine: [long].
TEST_CASE("Setup::fast tension_x is quasi-static", "[specimens][quasi_static]") {
  const Result& r = guard_run("tension_x fast", Setup::fast(Test::tension_x));
  INFO(r.stats.verdict.detail);
  CHECK(r.stats.verdict.quasi_static);
  std::printf("  largest stress fall below its peak: %.3g (limit %.3g)\n", largest_drop(r.curve),
              QuasiStaticLimits{}.load_drop);
}

TEST_CASE("Setup::fast tension_y, compression_prism and compression_cylinder are quasi-static",
          "[specimens][quasi_static][long]") {
  for (Test t : {Test::tension_y, Test::compression_prism, Test::compression_cylinder}) {
    const Result& r = guard_run(std::string(to_string(t)) + " fast", Setup::fast(t));
    INFO(to_string(t) << ": " << r.stats.verdict.detail);
    CHECK(r.stats.verdict.quasi_static);
    std::printf("  largest stress fall below its peak: %.3g (limit %.3g)\n", largest_drop(r.curve),
                QuasiStaticLimits{}.load_drop);
  }
}
