// The same specimen object solved both ways: the explicit engine run slowly (smooth velocity
// ramp, loading time >> wave transit) and the static path interpreting the same prescribed
// velocity as displacement history. Nominal stress vs stretch must agree within 1 %; the
// explicit fixed-grip load cell is compared (the driven grip also carries inertia while the
// ramp accelerates the block, see tests/fe/hex_uniaxial_test.cpp).
#include "static_test_util.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace calib::fe;
using namespace calib::fe::test;

namespace {
struct Curve {
  std::vector<double> lam, P;
  double at(double l) const {
    for (std::size_t k = 0; k + 1 < lam.size(); ++k)
      if ((l - lam[k]) * (l - lam[k + 1]) <= 0) {
        const double w = (l - lam[k]) / (lam[k + 1] - lam[k]);
        return (1 - w) * P[k] + w * P[k + 1];
      }
    return std::nan("");
  }
};
}  // namespace

TEST_CASE("static path and a slow explicit run of the same block agree within 1 %",
          "[fe_static][explicit]") {
  const BlockSpec spec{.nx = 3, .ny = 2, .nz = 2, .lx = 3.0, .ly = 2.0, .lz = 2.0};
  const double t_ramp = 0.2, v = 1.0, lam_end = 1.5;
  const double t_end = (lam_end - 1.0) * spec.lx / v + 0.5 * t_ramp;
  const double A = spec.ly * spec.lz;

  Curve stat;
  {
    Model model;
    auto b = make_uniaxial(model, spec, smooth_ramp(v, t_ramp));
    const Index probe = b.end.back();
    StaticOptions opt;
    opt.t_end = t_end;
    opt.output_dt = 0.01;
    solve_static_path(model, opt, [&](Model& m, const StaticState& s) {
      stat.lam.push_back(m.nodes().x[0][probe] / b.L);
      stat.P.push_back(-s.reaction(b.base)[0] / A);
    });
  }
  double max_err = 0.0, max_err_cf = 0.0;
  for (std::size_t k = 0; k < stat.lam.size(); ++k)  // at the static states themselves
    if (stat.lam[k] > 1.05)
      max_err_cf = std::max(max_err_cf, std::abs(stat.P[k] / closed_form_P(stat.lam[k]) - 1.0));
  int n = 0;
  {
    Model model;
    auto b = make_uniaxial(model, spec, smooth_ramp(v, t_ramp));
    const Index probe = b.end.back();
    const auto rs = model.run(t_end, Output::every_time(0.01), [&](Model& m) {
      if (m.steps() == 0 || m.output_time() < t_ramp) return;
      const double lam = m.position_at_output(probe, 0) / b.L;
      if (lam < 1.05) return;  // P ~ 0: relative error meaningless
      const double Pb = -m.reaction(b.base)[0] / A;
      const double Ps = stat.at(lam);
      max_err = std::max(max_err, std::abs(Pb / Ps - 1.0));
      ++n;
    });
    std::printf(
        "[static vs explicit] %d samples, stretch 1.05..1.5: max |P_explicit / P_static - 1| = "
        "%.2e "
        "(static vs closed form %.1e); explicit %ld steps in %.3f s\n",
        n, max_err, max_err_cf, rs.steps, rs.wall_seconds);
  }
  CHECK(n > 20);
  CHECK(max_err < 0.01);
  CHECK(max_err_cf < 1e-6);
}
