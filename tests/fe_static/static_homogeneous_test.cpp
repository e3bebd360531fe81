// Homogeneous uniaxial tension and compression (stretch 0.5 .. 2.0) of a block with free
// lateral faces, solved on the static path: nominal stress and lateral stretch against the
// closed form of the law (models/homogeneous.hpp: lateral stretch by Newton on zero lateral
// stress). A homogeneous state is exact for the F-bar hex (F_bar = F), so the only errors
// left are the Newton tolerance and round-off: the test asks for 1e-6, not the 0.5 % an
// explicit run needs. Also: Newton converges quadratically (iterations per step reported).
#include "static_test_util.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace calib::fe;
using namespace calib::fe::test;

namespace {

struct Sweep {
  double max_err_P = 0.0, max_err_l2 = 0.0, max_err_base = 0.0, lam_end = 1.0;
  int samples = 0;
  StaticStats stats;
};

Sweep sweep(double lam_end, int nout, StaticOptions opt = {}) {
  Model model;
  const double v = lam_end - 1.0;  // mm/ms for L = 1... scaled below
  const BlockSpec spec{.nx = 3, .ny = 2, .nz = 2, .lx = 3.0, .ly = 2.0, .lz = 2.0};
  auto b = make_uniaxial(model, spec, [v, L = spec.lx](double) { return v * L; });
  opt.t_end = 1.0;
  opt.output_dt = 1.0 / nout;
  Sweep s;
  const Index probe_y = b.blk.node(spec.nx, spec.ny, spec.nz);
  s.stats = solve_static_path(model, opt, [&](Model& m, const StaticState& st) {
    const double lam = m.nodes().x[0][probe_y] / b.L;
    const double l2 = m.nodes().x[1][probe_y] / b.W;
    s.lam_end = lam;
    if (st.time() == 0.0) return;
    const double A = b.W * b.H;
    const double P = st.reaction(b.end)[0] / A, Pb = -st.reaction(b.base)[0] / A;
    const double Pref = closed_form_P(lam), l2ref = closed_form_l2(lam);
    s.max_err_P = std::max(s.max_err_P, std::abs(P / Pref - 1.0));
    s.max_err_base = std::max(s.max_err_base, std::abs(Pb / Pref - 1.0));
    s.max_err_l2 = std::max(s.max_err_l2, std::abs(l2 / l2ref - 1.0));
    ++s.samples;
    if (verbose())
      std::printf("lam %.4f P %.9f Pref %.9f err %.2e l2 err %.2e newton %d\n", lam, P, Pref,
                  P / Pref - 1, l2 / l2ref - 1, st.step().newton_iterations);
  });
  return s;
}

}  // namespace

TEST_CASE("static uniaxial tension to stretch 2 matches the closed form to 1e-6",
          "[fe_static][homogeneous]") {
  const Sweep s = sweep(2.0, 10);
  std::printf(
      "[static tension 1 -> 2] max rel err P %.2e (base %.2e), l2 %.2e; steps %d, newton %d, cuts "
      "%d\n",
      s.max_err_P, s.max_err_base, s.max_err_l2, s.stats.steps, s.stats.newton_iterations,
      s.stats.failed_steps);
  CHECK(s.lam_end == Approx(2.0).epsilon(1e-12));
  CHECK(s.samples == 10);
  CHECK(s.max_err_P < 1e-6);
  CHECK(s.max_err_base < 1e-6);
  CHECK(s.max_err_l2 < 1e-6);
}

TEST_CASE("static uniaxial compression to stretch 0.5 matches the closed form to 1e-6",
          "[fe_static][homogeneous]") {
  const Sweep s = sweep(0.5, 10);
  std::printf(
      "[static compression 1 -> 0.5] max rel err P %.2e (base %.2e), l2 %.2e; steps %d, newton %d, "
      "cuts %d\n",
      s.max_err_P, s.max_err_base, s.max_err_l2, s.stats.steps, s.stats.newton_iterations,
      s.stats.failed_steps);
  CHECK(s.lam_end == Approx(0.5).epsilon(1e-12));
  CHECK(s.samples == 10);
  CHECK(s.max_err_P < 1e-6);
  CHECK(s.max_err_base < 1e-6);
  CHECK(s.max_err_l2 < 1e-6);
}

TEST_CASE("static Newton converges quadratically near the solution", "[fe_static][newton]") {
  // One step 1 -> 1.05 started from the undeformed interior (no predictor), so Newton has
  // several iterations to show its rate. Quadratic: r_k+1 <= C r_k^2 with a modest C once
  // r_k < 1e-2, until round-off (1e-13). Measured C ~ 9-26 (printed).
  StaticOptions opt;
  opt.tangent_predictor = false;
  opt.force_tol = 1e-13;
  const Sweep s = sweep(1.05, 1, opt);
  REQUIRE(s.stats.steps == 1);
  int checked = 0;
  for (const auto& st : s.stats.step_info) {
    std::printf(
        "[newton] step 1 -> 1.05 without predictor: %d iterations, %d tangents, %zu residual "
        "evaluations; per iterate:",
        st.newton_iterations, st.tangent_setups, st.residual_history.size());
    for (double r : st.iterate_residuals) std::printf(" %.1e", r);
    std::printf("\n");
    const auto& h = st.iterate_residuals;
    for (std::size_t k = 0; k + 1 < h.size(); ++k)
      if (h[k] < 1e-2 && h[k + 1] > 1e-13) {
        std::printf("[newton] r %.1e -> %.1e: C = r_k+1 / r_k^2 = %.1f\n", h[k], h[k + 1],
                    h[k + 1] / (h[k] * h[k]));
        CHECK(h[k + 1] <= 50 * h[k] * h[k]);
        ++checked;
      }
  }
  CHECK(checked >= 3);
  CHECK(s.max_err_P < 1e-6);
}

TEST_CASE("static path with the predictor: few Newton iterations per step", "[fe_static][newton]") {
  const Sweep s = sweep(2.0, 10);
  for (const auto& st : s.stats.step_info) {
    std::printf("[predictor] t %.2f: %d iterations:", st.t, st.newton_iterations);
    for (double r : st.iterate_residuals) std::printf(" %.1e", r);
    std::printf("\n");
    CHECK(st.newton_iterations <= 5);
  }
  // Modified Newton (KINSOL msbset = 10): fewer factorisations, same answer.
  StaticOptions mod;
  mod.max_setup_calls = 10;
  const Sweep m = sweep(2.0, 10, mod);
  std::printf(
      "[modified Newton] steps %d, iterations %d, factorisations %d (full Newton: iterations %d, "
      "factorisations %d)\n",
      m.stats.steps, m.stats.newton_iterations, m.stats.factorizations, s.stats.newton_iterations,
      s.stats.factorizations);
  CHECK(m.max_err_P < 1e-6);
  CHECK(m.stats.factorizations < s.stats.factorizations);
}
