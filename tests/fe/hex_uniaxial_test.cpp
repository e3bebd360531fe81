// Homogeneous uniaxial tension (to stretch 2) and compression (to 0.4) of a block with free
// lateral faces (symmetry on three faces), loaded slowly by a smooth velocity ramp: the
// nominal stress must follow the closed form of the law within 0.5 %. The closed form solves
// the lateral stretch from zero lateral Cauchy stress by Newton on models/ cauchy() (an
// independent solver, not the element). The incompressible MR formula is printed for reference.
#include "calib/fe/model.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace calib::fe;
using calib::models::Mat3;
using calib::models::MooneyRivlin027;
using calib::models::MooneyRivlinSplit;

namespace {

// Nominal stress P11 of uniaxial stress at stretch lam; lateral stretch by Newton on sigma22 = 0.
template <class Law> double uniaxial_nominal(const Law& law, double lam) {
  auto s22 = [&](double mu) { return law.cauchy(calib::models::diag_stretch(lam, mu, mu))(1, 1); };
  double mu = 1.0 / std::sqrt(lam);
  for (int it = 0; it < 60; ++it) {
    const double h = 1e-7 * mu;
    const double r = s22(mu);
    const double dr = (s22(mu + h) - s22(mu - h)) / (2 * h);
    const double step = r / dr;
    mu -= step;
    if (std::abs(step) < 1e-15 * mu) break;
  }
  REQUIRE(std::abs(s22(mu)) < 1e-9);
  return law.cauchy(calib::models::diag_stretch(lam, mu, mu))(0, 0) * mu * mu;  // P = J sigma / lam
}

double incompressible_nominal(double C10, double C01, double lam) {
  return 2.0 * (lam - 1.0 / (lam * lam)) * (C10 + C01 / lam);
}

struct Result {
  double max_err = 0.0, max_err_driven = 0.0, max_err_incomp = 0.0, max_ke_ratio = 0.0,
         lam_reached = 1.0;
  int samples = 0;
};

Result run_uniaxial(const RubberLaw& law, double lam_end, double C10, double C01) {
  const double L = 2.0, W = 2.0;
  Model model;
  auto blk = add_block(model.nodes(), {.nx = 2, .ny = 2, .nz = 2, .lx = L, .ly = W, .lz = W});
  model.add_hexes("rubber", blk.hexes, law, 1.02e-3);
  model.bc().fix(blk.face(Face::xmin), kDofX);
  model.bc().fix(blk.face(Face::ymin), kDofY);
  model.bc().fix(blk.face(Face::zmin), kDofZ);
  const NodeSet end = blk.face(Face::xmax);
  const NodeSet base = blk.face(Face::xmin);
  // Loading time 1.3-2.1 ms >> axial bar-wave transit 2 mm / 166 mm/ms = 0.012 ms.
  const double v = lam_end > 1 ? 1.0 : -1.0, t_ramp = 0.2;
  model.bc().prescribe_velocity(end, 0, smooth_ramp(v, t_ramp));
  const double t_end = (lam_end - 1.0) * L / v + 0.5 * t_ramp;
  Result res;
  const Index probe = end.back();
  model.run(t_end, Output::every_time(0.01), [&](Model& m) {
    if (m.steps() == 0) return;
    const double lam = m.position_at_output(probe, 0) / L;
    const double P = m.reaction(end)[0] / (W * W);
    const double Pb = -m.reaction(base)[0] / (W * W);
    const double Pref = std::visit([&](const auto& l) { return uniaxial_nominal(l, lam); }, law);
    const auto& e = m.energies();
    if (m.output_time() > t_ramp && e.internal > 0)
      res.max_ke_ratio = std::max(res.max_ke_ratio, e.kinetic / e.internal);
    res.lam_reached = lam;
    if (std::abs(lam - 1.0) < 0.02) return;  // stress ~ 0: relative error meaningless
    if (std::getenv("CALIB_TEST_VERBOSE"))
      std::printf("lam %.4f t %.4f P %.5f Pb %.5f Pref %.5f err %.2e\n", lam, m.output_time(), P,
                  Pb, Pref, P / Pref - 1);
    ++res.samples;
    // Load cell on the fixed grip: every sample. Driven grip: it also carries the inertia of
    // the block while the ramp accelerates it (up to 1.2 % near stretch 1), so after the ramp.
    res.max_err = std::max(res.max_err, std::abs(Pb / Pref - 1.0));
    if (m.output_time() > t_ramp)
      res.max_err_driven = std::max(res.max_err_driven, std::abs(P / Pref - 1.0));
    res.max_err_incomp =
        std::max(res.max_err_incomp, std::abs(P / incompressible_nominal(C10, C01, lam) - 1.0));
  });
  return res;
}

}  // namespace

TEST_CASE("uniaxial tension to 2.0 and compression to 0.4 follow the closed form within 0.5 %",
          "[hex][uniaxial]") {
  const MooneyRivlin027<double> mr{0.5, 4.2, 0.495};
  const auto split = MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
  for (int form = 0; form < 2; ++form)
    for (double lam_end : {2.0, 0.4}) {
      const RubberLaw law = form == 0 ? RubberLaw(mr) : RubberLaw(split);
      const Result r = run_uniaxial(law, lam_end, 0.5, 4.2);
      std::printf(
          "uniaxial %s to %.1f: %d samples, max |P/P_law - 1| fixed grip %.2e, driven grip (after "
          "ramp) %.2e, "
          "KE/IE max %.2e, max |P/P_incompressible - 1| = %.2e\n",
          form == 0 ? "MAT_027" : "split", lam_end, r.samples, r.max_err, r.max_err_driven,
          r.max_ke_ratio, r.max_err_incomp);
      CHECK(r.samples > 50);
      CHECK(std::abs(r.lam_reached - lam_end) < 0.01);
      CHECK(r.max_err < 0.005);
      CHECK(r.max_err_driven < 0.005);
      CHECK(r.max_ke_ratio < 0.01);
      // Reference only: at nu = 0.495 the compressible laws leave the incompressible formula
      // by up to ~9 % (MAT_027 in compression, its I3 terms); a sanity bound, not a target.
      CHECK(r.max_err_incomp < 0.15);
    }
}
