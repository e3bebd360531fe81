// The calibration machinery on cheap simulators: validation before any simulation, rejected
// steps where a simulator fails, checkpoint/resume, global starts, identifiability (E*A),
// Drucker constraint, outputs, cord scaling ([KM07] Eq. 6).
#include "fit_test_util.hpp"

#include "calib/fit/cord_scaling.hpp"
#include "calib/fit/definition.hpp"
#include "calib/fit/report.hpp"
#include "calib/io/cards.hpp"
#include "calib/io/error.hpp"
#include "calib/io/params.hpp"
#include "calib/io/rubber_cards.hpp"
#include "models/homogeneous.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>

using namespace calib::fit;
using fit_test::rel;
using nlohmann::json;

namespace fit_test_poison {
struct State {
  std::mutex mutex;
  long calls = 0, poisoned = 0;
  std::optional<std::array<double, 2>> poison;
};
struct Kind {
  calib::fit::SpecimenKind kind;
  std::shared_ptr<State> state;
};
}  // namespace fit_test_poison

namespace {

// Data of the exp_test specimen at A1 = 1, A2 = 2, a definition fitting them from (0.2, 0.5).
json exp_definition(const std::filesystem::path& dir) {
  const auto x = fit_test::linspace(1.0, 2.0, 21);
  std::vector<double> y;
  for (double v : x) y.push_back(1.0 * (std::exp(2.0 * (v - 1.0)) - 1.0));
  fit_test::write_csv(dir / "exp.csv", x, y);
  return json{
      {"name", "exp"},
      {"parameters",
       {{"A1", {{"value", 0.2}, {"free", true}}}, {"A2", {{"value", 0.5}, {"free", true}}}}},
      {"experiments", json::array({{{"name", "e"}, {"csv", "exp.csv"}, {"specimen", "exp_test"}}})},
      {"optimizer",
       {{"max_iterations", 100},
        {"function_tolerance", 1e-14},
        {"gradient_tolerance", 1e-16},
        {"parameter_tolerance", 1e-14},
        {"initial_trust_region_radius", 100.0}}}};
}

SpecimenRegistry registry_with(const SpecimenKind& k) {
  SpecimenRegistry r = default_registry();
  r.add(k);
  return r;
}

}  // namespace

TEST_CASE("bad input stops before any simulation with a clear message", "[fit][validation-input]") {
  const auto dir = fit_test::temp_dir("bad");
  auto calls = std::make_shared<std::atomic<long>>(0);
  const auto reg = registry_with(fit_test::exp_kind(1e9, calls));
  const json good = exp_definition(dir);
  auto expect_invalid = [&](json j, const std::string& needle) {
    bool threw = false;
    try {
      const auto def = parse_definition(j, dir);
      run_fit(def, reg, {});
    } catch (const std::invalid_argument& e) {
      threw = true;
      INFO(e.what());
      CHECK(std::string(e.what()).find(needle) != std::string::npos);
    }
    CHECK(threw);
  };
  {
    json j = good;
    j["parameters"]["A1"]["lower"] = 3.0;
    j["parameters"]["A1"]["upper"] = 1.0;
    expect_invalid(j, "lower bound");
  }
  {
    json j = good;
    j["parameters"]["A1"]["value"] = 50.0;
    expect_invalid(j, "outside its bounds");
  }
  {
    json j = good;
    j["experiments"][0]["specimen"] = "tension_z";
    expect_invalid(j, "unknown specimen 'tension_z'");
  }
  {
    json j = good;
    j["optimiser"] = json::object();
    expect_invalid(j, "unknown key 'optimiser'");
  }
  {
    json j = good;
    j["experiments"][0]["wieght"] = 2.0;
    expect_invalid(j, "unknown key 'wieght'");
  }
  {
    json j = good;
    j["experiments"][0]["specimen"] = "homogeneous";
    j["experiments"][0]["settings"] = {{"mode", "uniaxial"}, {"colour", "red"}};
    expect_invalid(j, "unknown key 'colour'");
  }
  {
    json j = good;
    j["parameters"]["cord_modulus"] = {{"value", 1.0}};
    expect_invalid(j, "unknown parameter");
  }
  {
    // An unknown global method once went through nlopt_algorithm_from_string, whose -1 for an
    // unknown name is no valid nlopt_algorithm (UBSan report in the sanitizer build, found by
    // tests/fuzz/fuzz_fit_definition on "mulrtitast").
    json j = good;
    j["optimizer"]["global"] = {{"method", "mulrtitast"}};
    expect_invalid(j,
                   "method 'mulrtitast' is neither none, multistart nor an NLopt algorithm name");
  }
  {
    // Integers out of int range must not go through static_cast (UBSan "1e+300 is outside the
    // range of representable values of type 'int'", found by tests/fuzz/fuzz_fit_definition),
    // in the definition and in a specimen's settings alike.
    json j = good;
    j["optimizer"]["max_iterations"] = 1e300;
    expect_invalid(j,
                   "'max_iterations' must be an integer in [-2147483648, 2147483647], got 1e+300");
    j = good;
    j["optimizer"]["global"] = {{"method", "multistart"}, {"seed", -1}};
    expect_invalid(j, "'seed' must be an integer in [0, 4294967295], got -1");
    j = good;
    j["experiments"][0]["specimen"] = "fe_homogeneous_block";
    j["experiments"][0]["settings"] = {{"cells", 2.5}};
    expect_invalid(j, "setting 'cells' must be an integer in [-2147483648, 2147483647], got 2.5");
  }
  {
    // Broken CSV: a non-numeric cell -> io::InputError naming file and line.
    std::ofstream(dir / "broken.csv") << "stretch,nominal_stress_MPa\n1,0\n1.5,abc\n2,3\n";
    json j = good;
    j["experiments"][0]["csv"] = "broken.csv";
    const auto def = parse_definition(j, dir);
    try {
      run_fit(def, reg, {});
      FAIL("no error");
    } catch (const calib::io::InputError& e) {
      CHECK(std::string(e.what()).find("broken.csv:3") != std::string::npos);
    }
  }
  CHECK(calls->load() == 0);  // not a single simulation was run
}

// Found by tests/fuzz/fuzz_fit_definition: a number outside double range ("1e400") made
// nlohmann throw out_of_range (406), which load_definition did not catch (only parse_error),
// so calib fit reported an internal failure (exit 1) instead of bad input (exit 2).
TEST_CASE("a fit definition with a number outside double range is an InputError",
          "[fit][validation-input]") {
  const auto dir = fit_test::temp_dir("overflow");
  const auto file = dir / "fit.json";
  std::ofstream(file) << "{\"name\": \"x\", \"optimizer\": {\"fd_step\": 1e400}}\n";
  try {
    load_definition(file);
    FAIL("no InputError");
  } catch (const calib::io::InputError& e) {
    CHECK(e.rule() == calib::io::InputRule::bad_metadata);
    CHECK(e.file() == file.string());
    CHECK(std::string(e.what()).find("number overflow parsing '1e400'") != std::string::npos);
  }
}

TEST_CASE("a failing trial point is a rejected step and the fit still converges", "[fit]") {
  const auto dir = fit_test::temp_dir("fail");
  auto calls = std::make_shared<std::atomic<long>>(0);
  // Control: without failures the first trial point overshoots to A2 > 2.3 (checked below).
  const auto def = parse_definition(exp_definition(dir), dir);
  const auto clean = run_fit(def, registry_with(fit_test::exp_kind(1e9, calls)), {});
  double max_trial_A2 = 0;
  for (const auto& h : clean.stages[0].history) max_trial_A2 = std::max(max_trial_A2, h.values[1]);
  // Failing region A2 > 2.3 (truth 2.0).
  const auto r = run_fit(def, registry_with(fit_test::exp_kind(2.3, calls)), {});
  std::printf(
      "failing region: %d rejected points, %d iterations, A1 %.10f A2 %.10f, cost %.3e (clean run: "
      "%d iterations)\n",
      r.failed_points, r.iterations, r.parameters.at("A1").value, r.parameters.at("A2").value,
      r.cost, clean.iterations);
  CHECK(r.failed_points >= 1);
  CHECK(r.converged);
  CHECK(rel(r.parameters.at("A1").value, 1.0) < 1e-6);
  CHECK(rel(r.parameters.at("A2").value, 2.0) < 1e-6);
  CHECK(rel(clean.parameters.at("A2").value, 2.0) < 1e-6);
}

// The exp_test curve with a "poisoned" neighbourhood round the first trial point of the fit:
// that point itself simulates, every other point whose distance from it (max norm) lies in
// (inner, outer) fails, as when every finite-difference neighbour of an accepted point inverts
// an element. One thread, so the call
// order (start, its 2 forward neighbours, then the first trial point) is fixed.
fit_test_poison::Kind poisoned_first_trial(double inner, double outer) {
  auto state = std::make_shared<fit_test_poison::State>();
  calib::fit::SpecimenKind k{"exp_test",
                             "test: A1 (exp(A2 (x-1)) - 1), poisoned round the first trial point",
                             "stretch",
                             "stress",
                             {}};
  k.make = [state, inner, outer](const json&) -> calib::fit::Simulator {
    return
        [state, inner, outer](const calib::models::MaterialSet& m, const std::vector<double>& x) {
          const std::array<double, 2> a{m.A1, m.A2};
          std::lock_guard<std::mutex> lock(state->mutex);
          const auto dist = [](const std::array<double, 2>& u, const std::array<double, 2>& v) {
            return std::max(std::abs(u[0] - v[0]), std::abs(u[1] - v[1]));
          };
          ++state->calls;
          if (state->calls == 4) state->poison = a;
          if (state->poison) {
            const double d = dist(a, *state->poison);
            if (d > inner && d < outer) {
              ++state->poisoned;
              throw calib::fe::SimulationFailure(
                  calib::fe::SimulationFailure::Kind::negative_jacobian, "test", 0, 0.0,
                  "injected failure: next to the first trial point");
            }
          }
          calib::fit::SimOutput o;
          for (double v : x) o.y.push_back(m.A1 * (std::exp(m.A2 * (v - 1.0)) - 1.0));
          return o;
        };
  };
  return {k, state};
}

TEST_CASE(
    "an accepted point whose finite-difference neighbours all fail: shorter steps, then a restart "
    "from the previous point",
    "[fit]") {
  const auto dir = fit_test::temp_dir("poison");
  json j = exp_definition(dir);
  // A small first trust region: the first trial point is a short step downhill, accepted.
  j["optimizer"].update({{"fd_scheme", "forward"},
                         {"fd_step", 1e-3},
                         {"threads", 1},
                         {"initial_trust_region_radius", 0.1}});
  const auto def = parse_definition(j, dir);
  // h = 1e-3 * max(|z|, 1) <= 2.1e-3 along the path. Ring (h/8, 2.5 h): the +-h neighbours fail,
  // the h/4 ones do not.
  {
    auto [kind, state] = poisoned_first_trial(0.2e-3, 2.5e-3);
    const auto r = run_fit(def, registry_with(kind), {});
    std::printf(
        "ring round the first trial point (%.6f, %.6f): %ld failed runs, %d shortened columns, %d "
        "restarts, A1 %.10f A2 %.10f, %s\n",
        (*state->poison)[0], (*state->poison)[1], state->poisoned, r.stages[0].fd_shrinks,
        r.stages[0].jacobian_restarts, r.parameters.at("A1").value, r.parameters.at("A2").value,
        r.stages[0].message.c_str());
    // The first trial point was accepted and differentiated through the shortened steps.
    CHECK(state->poisoned >= 2);
    CHECK(r.stages[0].fd_shrinks >= 1);
    CHECK(r.stages[0].jacobian_restarts == 0);
    CHECK(r.converged);
    CHECK(rel(r.parameters.at("A1").value, 1.0) < 1e-6);
    CHECK(rel(r.parameters.at("A2").value, 2.0) < 1e-6);
  }
  // Island of 0.05 (the first step is ~1.4 long and ends 0.14 from the minimum): no neighbour of
  // the first trial point, however short, can run. Ceres accepts it and then cannot evaluate its
  // Jacobian; rather than terminating ("Residual and Jacobian evaluation failed", the stage
  // unconverged at that point) the solve restarts from the start with a quarter of the radius and
  // still reaches the minimum.
  {
    auto [kind, state] = poisoned_first_trial(0.0, 0.05);
    const auto r = run_fit(def, registry_with(kind), {});
    const auto& p = *state->poison;
    std::printf(
        "island round the first trial point (%.6f, %.6f): %ld failed runs, %d shortened columns, "
        "%d restarts, A1 %.10f A2 %.10f, %s\n",
        p[0], p[1], state->poisoned, r.stages[0].fd_shrinks, r.stages[0].jacobian_restarts,
        r.parameters.at("A1").value, r.parameters.at("A2").value, r.stages[0].message.c_str());
    REQUIRE(std::max(std::abs(p[0] - 1.0), std::abs(p[1] - 2.0)) >
            0.05);  // the minimum itself is not poisoned
    CHECK(r.stages[0].jacobian_restarts >= 1);
    CHECK(r.converged);
    CHECK(rel(r.parameters.at("A1").value, 1.0) < 1e-6);
    CHECK(rel(r.parameters.at("A2").value, 2.0) < 1e-6);
    // The history numbers iterations on across the restart.
    for (std::size_t i = 1; i < r.stages[0].history.size(); ++i)
      CHECK(r.stages[0].history[i].iteration > r.stages[0].history[i - 1].iteration);
  }
}

// OptimizerOptions::relative_offset (Bates & Watts 1981): the offset R bounds the distance to
// the least-squares point in units of the confidence region, |theta - theta*|_j <= R sqrt(p)
// sigma_j to first order. On data with noise, a stage that stops at R < 0.1 must therefore be
// within 0.1 sqrt(2) = 0.14 standard errors of the fully converged answer (bound 0.2: the
// linearisation at the stopping point), and say why it stopped; on exact data the test never
// fires (|Q1' r| ~ |r|) and the tight tolerances decide, as the other tests here check.
TEST_CASE(
    "relative offset: a noisy fit stops within a tenth of its confidence radius of the converged "
    "answer",
    "[fit]") {
  const auto dir = fit_test::temp_dir("offset");
  json j = exp_definition(dir);  // tight tolerances; its exact exp.csv replaced by noisy data below
  const auto x = fit_test::linspace(1.0, 2.0, 41);
  std::vector<double> y;
  std::mt19937 rng(20261217);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (double v : x) y.push_back(1.0 * (std::exp(2.0 * (v - 1.0)) - 1.0) * (1.0 + noise(rng)));
  fit_test::write_csv(dir / "exp.csv", x, y);
  auto calls = std::make_shared<std::atomic<long>>(0);
  const auto reg = registry_with(fit_test::exp_kind(1e9, calls));
  j["optimizer"]["initial_trust_region_radius"] = 1.0;
  json full = j;
  full["optimizer"]["relative_offset"] = 0.0;
  const auto r_full = run_fit(parse_definition(full, dir), reg, {});
  const auto r_early = run_fit(parse_definition(j, dir), reg, {});
  REQUIRE(r_full.converged);
  REQUIRE(r_early.converged);
  const auto& id = r_full.stages[0].ident;
  REQUIRE(id.std_error.size() == 2);
  std::printf(
      "relative offset 0.1: %d iterations (%s); off: %d iterations; A1 %.6f vs %.6f (se %.4f), A2 "
      "%.6f vs %.6f (se %.4f)\n",
      r_early.iterations, r_early.stages[0].message.c_str(), r_full.iterations,
      r_early.parameters.at("A1").value, r_full.parameters.at("A1").value, id.std_error[0],
      r_early.parameters.at("A2").value, r_full.parameters.at("A2").value, id.std_error[1]);
  CHECK(r_early.stages[0].message.find("relative offset") != std::string::npos);
  CHECK(r_early.iterations < r_full.iterations);
  CHECK(std::abs(r_early.parameters.at("A1").value - r_full.parameters.at("A1").value) <
        0.2 * id.std_error[0]);
  CHECK(std::abs(r_early.parameters.at("A2").value - r_full.parameters.at("A2").value) <
        0.2 * id.std_error[1]);
  // Off by default only where asked: a bad value is refused before any simulation.
  json bad = j;
  bad["optimizer"]["relative_offset"] = -1.0;
  CHECK_THROWS_AS(parse_definition(bad, dir), std::invalid_argument);
}

// "residual": "relative" against the closed form it rests on: for a scatter proportional to the
// value (sigma_i = s |y_i|, the synthetic set's noise model), weighted least squares with
// w_i = 1 / |y_i| is the maximum-likelihood estimator. Monte Carlo over 100 seeded data sets of
// the exp_test curve (21 points from y = 0 to 6.4, 2 % multiplicative noise):
//   - the weighted residuals share one variance, so sqrt(mean sigma^2) estimates s = 0.02
//     (sd of the mean of 100 chi-square/19 draws: 3.2 %; bound 8 %);
//   - the reported standard error of A2 matches the scatter of the estimates (the sd of a
//     100-sample sd is 7 %; bound 25 %);
//   - the estimates scatter less than the absolute residuals' (which let the top few points,
//     with the largest absolute noise, fix the fit).
TEST_CASE("relative residuals: the maximum-likelihood fit for a scatter proportional to the value",
          "[fit]") {
  const auto dir = fit_test::temp_dir("relres");
  const json base = exp_definition(dir);
  const auto x = fit_test::linspace(1.0, 2.0, 21);
  auto calls = std::make_shared<std::atomic<long>>(0);
  const auto reg = registry_with(fit_test::exp_kind(1e9, calls));
  constexpr int kSets = 100;
  std::vector<double> a2_abs, a2_rel, se_rel, s2_rel;
  for (int k = 0; k < kSets; ++k) {
    std::mt19937 rng(1000u + static_cast<unsigned>(k));
    std::normal_distribution<double> noise(0.0, 0.02);
    std::vector<double> y;
    for (double v : x) y.push_back((std::exp(2.0 * (v - 1.0)) - 1.0) * (1.0 + noise(rng)));
    fit_test::write_csv(dir / "exp.csv", x, y);
    for (const bool relative : {false, true}) {
      json j = base;
      j["optimizer"]["relative_offset"] = 0.0;
      if (relative) j["experiments"][0]["residual"] = "relative";
      const auto r = run_fit(parse_definition(j, dir), reg, {});
      REQUIRE(r.converged);
      (relative ? a2_rel : a2_abs).push_back(r.parameters.at("A2").value);
      if (relative)
        se_rel.push_back(r.stages[0].ident.std_error[1]),
            s2_rel.push_back(r.stages[0].ident.sigma2);
      // The report's per-experiment line says how it was weighted; the weighted rms of relative
      // residuals is the relative scatter, sqrt(2 cost / n) = sqrt(sigma^2 (n - p) / n).
      const auto& f = r.stages[0].fits.at(0);
      CHECK(f.weighting == (relative ? "relative" : "absolute"));
      if (relative)
        CHECK(rel(f.weighted_rms, std::sqrt(r.stages[0].ident.sigma2 * 19.0 / 21.0)) < 1e-6);
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double e : v) m += e / v.size();
    return m;
  };
  auto sd = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double q = 0;
    for (double e : v) q += (e - m) * (e - m);
    return std::sqrt(q / (v.size() - 1));
  };
  const double s_hat = std::sqrt(mean(s2_rel));
  std::printf(
      "relative residuals, %d data sets: sd of A2 %.5f (absolute residuals %.5f, ratio %.2f); mean "
      "reported se %.5f; "
      "sqrt(mean sigma^2) %.5f (noise 0.02); mean A2 %.5f\n",
      kSets, sd(a2_rel), sd(a2_abs), sd(a2_abs) / sd(a2_rel), mean(se_rel), s_hat, mean(a2_rel));
  CHECK(std::abs(s_hat / 0.02 - 1.0) < 0.08);
  CHECK(std::abs(mean(se_rel) / sd(a2_rel) - 1.0) < 0.25);
  CHECK(sd(a2_rel) < sd(a2_abs));
  CHECK(std::abs(mean(a2_rel) - 2.0) < 3.0 * sd(a2_rel) / std::sqrt(double(kSets)));
  // Refused before any simulation: an unknown kind, a floor without "relative", relative with
  // normalize.
  json bad = base;
  bad["experiments"][0]["residual"] = "percent";
  CHECK_THROWS_AS(parse_definition(bad, dir), std::invalid_argument);
  bad = base;
  bad["experiments"][0]["relative_floor"] = 1e-2;
  CHECK_THROWS_AS(parse_definition(bad, dir), std::invalid_argument);
  bad = base;
  bad["experiments"][0]["residual"] = "relative";
  bad["experiments"][0]["normalize"] = true;
  CHECK_THROWS_AS(parse_definition(bad, dir), std::invalid_argument);
  bad["experiments"][0]["normalize"] = false;
  bad["experiments"][0]["relative_floor"] = 0.0;
  CHECK_THROWS_AS(parse_definition(bad, dir), std::invalid_argument);
}

TEST_CASE("a fit killed after k iterations resumes from its checkpoint to the same answer",
          "[fit]") {
  const auto dir = fit_test::temp_dir("resume");
  auto calls = std::make_shared<std::atomic<long>>(0);
  const auto reg = registry_with(fit_test::exp_kind(1e9, calls));
  json j = exp_definition(dir);
  // Two stages so the checkpoint also carries a completed stage.
  j["stages"] = json::array(
      {{{"name", "a2_only"}, {"free", {"A2"}}}, {{"name", "both"}, {"free", {"A1", "A2"}}}});
  const auto def = parse_definition(j, dir);
  RunOptions ro;
  ro.output_dir = dir / "ref";
  const auto ref = run_fit(def, reg, ro);
  REQUIRE(ref.converged);
  REQUIRE(ref.iterations >= 5);
  for (int k : {1, 3, ref.stages[0].iterations + 1}) {
    RunOptions killed;
    killed.output_dir = dir / ("k" + std::to_string(k));
    killed.stop_after_iterations = k;
    const auto part = run_fit(def, reg, killed);
    REQUIRE(part.interrupted);
    CHECK(part.iterations == k);
    RunOptions res = killed;
    res.stop_after_iterations = -1;
    res.resume = true;
    const auto fin = run_fit(def, reg, res);
    std::printf(
        "killed after %d of %d iterations, resumed: A1 %.15g vs %.15g, A2 %.15g vs %.15g, %d "
        "iterations\n",
        k, ref.iterations, fin.parameters.at("A1").value, ref.parameters.at("A1").value,
        fin.parameters.at("A2").value, ref.parameters.at("A2").value, fin.iterations);
    CHECK(fin.converged);
    CHECK(fin.resumed);
    CHECK(rel(fin.parameters.at("A1").value, ref.parameters.at("A1").value) < 1e-8);
    CHECK(rel(fin.parameters.at("A2").value, ref.parameters.at("A2").value) < 1e-8);
    CHECK(fin.stages.size() == 2);
  }
  // A checkpoint of another definition is refused.
  json other = j;
  other["name"] = "other";
  RunOptions res;
  res.output_dir = dir / "k1";
  res.resume = true;
  CHECK_THROWS_AS(run_fit(parse_definition(other, dir), reg, res), std::invalid_argument);
}

TEST_CASE("global starts: multistart and an NLopt algorithm reach the minimum", "[fit]") {
  const auto dir = fit_test::temp_dir("global");
  auto calls = std::make_shared<std::atomic<long>>(0);
  const auto reg = registry_with(fit_test::exp_kind(1e9, calls));
  for (const char* method : {"multistart", "GN_CRS2_LM", "LN_BOBYQA"}) {
    json j = exp_definition(dir);
    j["parameters"]["A1"].update({{"lower", 0.01}, {"upper", 5.0}});
    j["parameters"]["A2"].update({{"lower", 0.01}, {"upper", 5.0}});
    j["optimizer"]["global"] = {
        {"method", method}, {"starts", 4}, {"seed", 7}, {"max_evaluations", 400}};
    const auto r = run_fit(parse_definition(j, dir), reg, {});
    std::printf("global %s: %zu global runs, A1 %.8f A2 %.8f\n", method,
                r.stages[0].global_starts.size(), r.parameters.at("A1").value,
                r.parameters.at("A2").value);
    CHECK(rel(r.parameters.at("A1").value, 1.0) < 1e-6);
    CHECK(rel(r.parameters.at("A2").value, 2.0) < 1e-6);
    CHECK(!r.stages[0].global_starts.empty());
  }
  json j = exp_definition(dir);
  j["optimizer"]["global"] = {{"method", "LD_LBFGS"}};
  CHECK_THROWS_AS(parse_definition(j, dir), std::invalid_argument);
  j["optimizer"]["global"] = {{"method", "GN_NOSUCH"}};
  CHECK_THROWS_AS(parse_definition(j, dir), std::invalid_argument);
}

TEST_CASE("identifiability flags E*A when cord E and area are both free on a cord-dominated test",
          "[fit]") {
  const auto dir = fit_test::temp_dir("ident");
  // Synthetic cord-dominated curve (cord_sheet_analytic, E = 250, A = 3, A1 0.5, A2 4.2).
  const auto reg = default_registry();
  const auto sim = reg.at("cord_sheet_analytic").make({{"cords_per_mm2", 0.1}});
  calib::models::MaterialSet m;
  const auto x = fit_test::linspace(1.0, 1.4, 21);
  auto y = sim(m, x).y;
  // 0.5 % multiplicative noise so that the residual variance is not zero.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.005);
  for (auto& v : y) v *= 1.0 + n(rng);
  fit_test::write_csv(dir / "cords.csv", x, y);
  // A rubber-only curve (as tension_y / compression pin the rubber in [KM07] section 4).
  std::vector<double> yr;
  for (double l : x)
    yr.push_back(
        calib::models::nominal_stress_incompressible(calib::models::Mode::uniaxial, 0.5, 4.2, l) *
        (1.0 + n(rng)));
  fit_test::write_csv(dir / "rubber.csv", x, yr);
  auto make = [&](bool E_free) {
    return json{{"name", "ident"},
                {"parameters",
                 {{"A2", {{"value", 3.0}, {"free", true}}},
                  {"cord_E", {{"value", 200.0}, {"free", E_free}}},
                  {"cord_area", {{"value", 2.0}, {"free", true}}}}},
                {"experiments",
                 json::array({{{"name", "c"},
                               {"csv", "cords.csv"},
                               {"specimen", "cord_sheet_analytic"},
                               {"settings", {{"cords_per_mm2", 0.1}}}},
                              {{"name", "r"},
                               {"csv", "rubber.csv"},
                               {"specimen", "homogeneous"},
                               {"settings", {{"mode", "uniaxial"}, {"compressible", false}}}}})}};
  };
  const auto both = run_fit(parse_definition(make(true), dir), reg, {});
  const auto& id = both.stages[0].ident;
  std::string all;
  for (const auto& f : id.flags) all += f + "\n";
  std::printf("E and A free: relative singular values %.3e %.3e %.3e; flags:\n%s",
              id.relative_singular[0], id.relative_singular[1], id.relative_singular[2],
              all.c_str());
  CHECK_FALSE(id.determined);
  CHECK(all.find("cord_E * cord_area^1") != std::string::npos);
  CHECK(all.find("fix one of them") != std::string::npos);
  // E*A itself is recovered.
  CHECK(rel(both.parameters.at("cord_E").value * both.parameters.at("cord_area").value, 750.0) <
        0.02);
  // Control: with E fixed (the paper's choice) everything is determined and A ~ 3.
  const auto fixedE = run_fit(parse_definition(
                                  [&] {
                                    auto j = make(false);
                                    j["parameters"]["cord_E"]["value"] = 250.0;
                                    return j;
                                  }(),
                                  dir),
                              reg, {});
  const auto& id2 = fixedE.stages[0].ident;
  std::printf("E fixed: A = %.4f +- %.4f, A2 = %.4f +- %.4f, flags %zu\n",
              fixedE.parameters.at("cord_area").value, id2.std_error[1],
              fixedE.parameters.at("A2").value, id2.std_error[0], id2.flags.size());
  for (const auto& f : id2.flags) std::printf("  %s\n", f.c_str());
  CHECK(id2.determined);
  CHECK(id2.flags.empty());
  CHECK(rel(fixedE.parameters.at("cord_area").value, 3.0) < 0.02);
  CHECK(id2.ci_low[1] < 3.0);
  CHECK(id2.ci_high[1] > 3.0);
}

TEST_CASE("Drucker: verdict in the result and the option to constrain to stable constants",
          "[fit]") {
  const auto dir = fit_test::temp_dir("drucker");
  // Data from the unstable set A1 = -0.3, A2 = 6.9 (models/drucker.hpp example).
  const auto x = fit_test::linspace(1.05, 3.0, 25);
  std::vector<double> y;
  for (double l : x)
    y.push_back(
        calib::models::nominal_stress_incompressible(calib::models::Mode::uniaxial, -0.3, 6.9, l));
  fit_test::write_csv(dir / "u.csv", x, y);
  json j{{"name", "dr"},
         {"parameters",
          {{"A1", {{"value", 0.5}, {"free", true}}}, {"A2", {{"value", 4.0}, {"free", true}}}}},
         {"experiments",
          json::array({{{"name", "u"},
                        {"csv", "u.csv"},
                        {"specimen", "homogeneous"},
                        {"settings", {{"mode", "uniaxial"}, {"compressible", false}}}}})}};
  const auto free = run_fit(parse_definition(j, dir), default_registry(), {});
  CHECK(std::abs(free.parameters.at("A1").value + 0.3) < 1e-6);
  CHECK_FALSE(free.drucker.stable);
  j["drucker"] = {{"constrain", true}};
  const auto con = run_fit(parse_definition(j, dir), default_registry(), {});
  std::printf(
      "Drucker: free fit A1 %.6f A2 %.6f (stable %d); constrained A1 %.6f A2 %.6f (stable %d)\n",
      free.parameters.at("A1").value, free.parameters.at("A2").value, free.drucker.stable,
      con.parameters.at("A1").value, con.parameters.at("A2").value, con.drucker.stable);
  CHECK(con.parameters.at("A1").value >= 0.0);
  CHECK(con.parameters.at("A1").value < 1e-8);
  CHECK(con.drucker.stable);
}

TEST_CASE("outputs: params.json, report.md, SVG plots and cards that read back", "[fit]") {
  const auto dir = fit_test::temp_dir("outputs");
  auto calls = std::make_shared<std::atomic<long>>(0);
  const auto def = parse_definition(exp_definition(dir), dir);
  const auto r = run_fit(def, registry_with(fit_test::exp_kind(1e9, calls)), {});
  const auto files = write_outputs(r, def, dir / "out");
  for (const char* f :
       {"params.json", "report.md", "fit_e.svg", "convergence.svg", "tyre.k", "tyre_abaqus.inp"})
    CHECK(std::filesystem::exists(dir / "out" / f));
  json p;
  std::ifstream(dir / "out" / "params.json") >> p;
  CHECK(rel(p["parameters"]["A2"]["value"].get<double>(), 2.0) < 1e-6);
  CHECK(p["parameters"]["A2"]["ci95"].size() == 2);
  for (const char* k :
       {"A1", "A2", "cord_E", "cord_area", "cord_angle_deg", "cost", "iterations", "wall_s"})
    CHECK(p.contains(k));
  std::stringstream k;
  k << std::ifstream(dir / "out" / "tyre.k").rdbuf();
  const auto deck = calib::io::parse_lsdyna_keyword(k.str(), "tyre.k");
  REQUIRE(deck.rubber);
  CHECK(rel(deck.rubber->a, r.parameters.at("A1").value) < 1e-6);
  std::stringstream svg;
  svg << std::ifstream(dir / "out" / "fit_e.svg").rdbuf();
  CHECK(svg.str().find("<polyline") != std::string::npos);
  CHECK(svg.str().find("measured") != std::string::npos);
  std::stringstream md;
  md << std::ifstream(dir / "out" / "report.md").rdbuf();
  CHECK(md.str().find("| A2 | 2 |") != std::string::npos);
}

// A material with Prony terms (models/prony.hpp), here fixed in the definition's material:
// params.json carries prony_terms and its rows, `calib export --params` reads them back, and the
// cards written beside it are the viscoelastic ones.
TEST_CASE("outputs: params.json and cards of a rubber with Prony terms", "[fit][prony]") {
  const auto dir = fit_test::temp_dir("outputs_prony");
  auto calls = std::make_shared<std::atomic<long>>(0);
  auto def = parse_definition(exp_definition(dir), dir);
  def.material.form = calib::models::RubberForm::split;
  def.material.prony_terms = 2;
  def.material.prony_g1 = 0.25;
  def.material.prony_g2 = 0.15;
  def.material.prony_tau1_ms = 0.5;
  def.material.prony_tau2_ms = 1000.0;
  const auto r = run_fit(def, registry_with(fit_test::exp_kind(1e9, calls)), {});
  write_outputs(r, def, dir / "out");
  const auto m = calib::io::read_material_params((dir / "out" / "params.json").string());
  CHECK(m.prony_terms == 2);
  CHECK(m.prony_g1 == 0.25);
  CHECK(m.prony_g2 == 0.15);
  CHECK(m.prony_tau1_ms == 0.5);
  CHECK(m.prony_tau2_ms == 1000.0);
  std::stringstream k;
  k << std::ifstream(dir / "out" / "tyre.k").rdbuf();
  const auto back = calib::io::rubber_material(calib::io::parse_lsdyna_keyword(k.str()), "tyre.k");
  CHECK(back.prony_terms == 2);
  CHECK(rel(back.prony_g1, 0.25) < 1e-6);  // 10-column fields: tests/io/cards_prony_test.cpp
  CHECK(rel(back.A2, r.parameters.at("A2").value) < 1e-6);
}

TEST_CASE("scale-cords reproduces [KM07] section 8 (Eq. 6)", "[fit]") {
  const auto s = scale_cords(9.365, 28.572, 3.0, 250.0);
  std::printf("scale-cords: beta %.5f, area %.4f mm^2, diameter %.4f -> %.4f mm\n", s.beta,
              s.area_coarse, s.diameter_fine, s.diameter_coarse);
  CHECK(s.beta == Approx(3.0509).epsilon(1e-4));
  CHECK(std::abs(s.beta - 3.047) < 0.005);                // the paper's printed value
  CHECK(s.diameter_fine == Approx(1.954).epsilon(1e-3));  // [KM07] 1.95 mm
  CHECK(std::abs(s.diameter_coarse - 3.4) < 0.05);        // [KM07] 3.4 mm
  CHECK(s.area_coarse == Approx(3.0 * s.beta));
  CHECK_THROWS_AS(scale_cords(0.0, 1.0), std::invalid_argument);
}
