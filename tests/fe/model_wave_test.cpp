// 1-D dilatational wave: a laterally constrained bar (uniaxial strain) driven by a smooth
// velocity pulse at one end; the pulse peak must travel at c = sqrt((K + 4G/3) / rho)
// (docs/theory.md 6.3) within 1 %.
#include "calib/fe/model.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

using namespace calib::fe;
using calib::models::MooneyRivlin027;
using calib::models::MooneyRivlinSplit;

namespace {

// Time of the maximum of a sampled signal, refined by a parabola through the top three samples.
double peak_time(const std::vector<double>& t, const std::vector<double>& y) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < y.size(); ++i)
    if (y[i] > y[k]) k = i;
  REQUIRE(k > 0);
  REQUIRE(k + 1 < y.size());
  const double h = t[k + 1] - t[k];  // constant step on an unstrained bar
  const double d = 0.5 * (y[k - 1] - y[k + 1]) / (y[k - 1] - 2 * y[k] + y[k + 1]);
  return t[k] + d * h;
}

double measured_speed(const RubberLaw& law, double rho, BulkViscosity bv) {
  const double h = 0.5, L = 60.0;
  Model model;
  auto blk = add_block(
      model.nodes(), {.nx = static_cast<int>(L / h), .ny = 1, .nz = 1, .lx = L, .ly = h, .lz = h});
  model.add_hexes("bar", blk.hexes, law, rho, bv);
  model.bc().fix(blk.all_nodes(), kDofY | kDofZ);  // uniaxial strain
  const double tau = 0.01;                         // pulse length 0.01 ms: about 20 elements long
  model.bc().prescribe_velocity(blk.face(Face::xmin), 0, smooth_pulse(0.01, tau));
  const Index n1 = blk.node(30, 0, 0), n2 = blk.node(90, 0, 0);  // x = 15 and 45 mm
  std::vector<double> t, v1, v2;
  model.run(0.06, Output::every_steps(1), [&](Model& m) {
    if (m.steps() == 0) return;
    t.push_back(m.time() - 0.5 * m.dt());  // nodes.v is v^(n+1/2)
    v1.push_back(m.nodes().v[0][n1]);
    v2.push_back(m.nodes().v[0][n2]);
  });
  return (model.nodes().X[0][n2] - model.nodes().X[0][n1]) / (peak_time(t, v2) - peak_time(t, v1));
}

}  // namespace

TEST_CASE("a velocity pulse in a laterally constrained bar travels at the dilatational wave speed",
          "[model][wave]") {
  const double rho = 1.02e-3;
  const MooneyRivlin027<double> mr{0.5, 4.2, 0.495};
  const double c = std::sqrt((mr.bulk_modulus() + 4.0 / 3.0 * mr.shear_modulus()) / rho);
  const auto split = MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
  REQUIRE(split.bulk_modulus() == Approx(mr.bulk_modulus()).epsilon(1e-12));
  for (int form = 0; form < 2; ++form)
    for (bool with_bv : {true, false}) {
      const RubberLaw law = form == 0 ? RubberLaw(mr) : RubberLaw(split);
      const double cm = measured_speed(law, rho, with_bv ? BulkViscosity{} : BulkViscosity{0, 0});
      std::printf(
          "wave %s, bulk viscosity %s: c analytic %.2f mm/ms, measured %.2f mm/ms, error %+.3f "
          "%%\n",
          form == 0 ? "MAT_027" : "split", with_bv ? "on" : "off", c, cm, 100 * (cm / c - 1));
      CHECK(std::abs(cm / c - 1.0) < 0.01);
    }
}
