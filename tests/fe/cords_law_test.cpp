// The MAT_071 cable law (models/cable.hpp, docs/theory.md 3.1) against hand values and an
// independent numerical integral of the force.
#include "calib/fe/cable.hpp"
#include "models/cable.hpp"

#include <catch2/catch.hpp>
#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <vector>

using calib::models::CableLaw;

namespace {
// Trapezoidal integral of F over [a, b] with n panels: an independent check of energy().
double integrate_force(const CableLaw<double>& law, double L0, double a, double b, int n = 200000) {
  double s = 0.0, h = (b - a) / n;
  for (int i = 0; i < n; ++i)
    s += 0.5 * h * (law.force(a + i * h, L0) + law.force(a + (i + 1) * h, L0));
  return s;
}
}  // namespace

TEST_CASE("cable law: linear E > 0 gives E CA strain in tension, nothing in compression",
          "[cords][law]") {
  const CableLaw<double> cord{250.0, 3.0};
  const double L0 = std::sqrt(7.5 * 7.5 + 2.5 * 2.5);  // the paper's diagonal, 7.906 mm
  CHECK(cord.stiffness(L0) == Approx(250.0 * 3.0 / L0).epsilon(1e-15));
  CHECK(cord.stiffness(L0) == Approx(94.868).epsilon(1e-4));  // 3.3's 94.9 N/mm
  for (double strain : {0.01, 0.2, 0.35})
    CHECK(cord.force(L0 * (1 + strain), L0) == Approx(250.0 * 3.0 * strain).epsilon(1e-12));
  // At 1e-6 strain, L - L0 cancels ~10 of 16 digits: the check can only be 1e-9 relative.
  CHECK(cord.force(L0 * (1 + 1e-6), L0) == Approx(250.0 * 3.0 * 1e-6).epsilon(1e-9));
  CHECK(cord.force(L0, L0) == 0.0);
  CHECK(cord.force(0.9 * L0, L0) == 0.0);
  CHECK(cord.energy(0.9 * L0, L0) == 0.0);
  const double F = cord.force(1.1 * L0, L0);
  CHECK(cord.energy(1.1 * L0, L0) == Approx(F * F / (2 * cord.stiffness(L0))).epsilon(1e-14));
}

TEST_CASE("cable law: E < 0 is a stiffness, OFFSET and F0 shift the slack point", "[cords][law]") {
  const double L0 = 10.0;
  const CableLaw<double> spring{-50.0, 3.0};
  CHECK(spring.stiffness(L0) == 50.0);
  CHECK(spring.force(10.4, L0) == Approx(20.0).epsilon(1e-14));

  // OFFSET > 0: initial tension (L0' = 9.5 < L0), so the cable pulls at L = L0.
  const CableLaw<double> pre{250.0, 3.0, 0.0, 0.5};
  CHECK(pre.rest_length(L0) == 9.5);
  CHECK(pre.force(L0, L0) == Approx(250.0 * 3.0 / 9.5 * 0.5).epsilon(1e-14));
  // OFFSET < 0: slack of 0.5 mm before it carries load.
  const CableLaw<double> slack{250.0, 3.0, 0.0, -0.5};
  CHECK(slack.force(10.4, L0) == 0.0);
  CHECK(slack.force(10.6, L0) == Approx(250.0 * 3.0 / 10.5 * 0.1).epsilon(1e-12));
  // F0 preload: F = max(F0 + K dL, 0), slack once K dL < -F0.
  const CableLaw<double> f0{-100.0, 1.0, 5.0};
  CHECK(f0.force(10.0, L0) == 5.0);
  CHECK(f0.force(9.96, L0) == Approx(1.0).epsilon(1e-12));
  CHECK(f0.force(9.94, L0) == 0.0);

  // energy(L) = integral of F from L0 (negative below L0 while the preload still acts).
  for (const auto* law : {&pre, &slack, &f0}) {
    for (double L : {9.0, 9.95, 10.0, 10.3, 11.0}) {
      const double ref =
          L >= L0 ? integrate_force(*law, L0, L0, L) : -integrate_force(*law, L0, L, L0);
      CHECK(law->energy(L, L0) == Approx(ref).margin(1e-9));
    }
  }
}

TEST_CASE("cable law: tabulated engineering stress-strain, elastic, tension only", "[cords][law]") {
  CableLaw<double> cord{250.0, 2.0};
  cord.curve_strain = {0.0, 0.02, 0.1};
  cord.curve_stress = {0.0, 10.0, 18.0};  // stiffening then softening slopes 500, 100 MPa
  const double L0 = 5.0;
  CHECK(cord.force(5.05, L0) == Approx(2.0 * 500.0 * 0.01).epsilon(1e-13));
  CHECK(cord.force(5.25, L0) == Approx(2.0 * (10.0 + 100.0 * 0.03)).epsilon(1e-13));
  CHECK(cord.force(5.75, L0) ==
        Approx(2.0 * (10.0 + 100.0 * 0.13)).epsilon(1e-13));  // last segment extrapolated
  CHECK(cord.force(4.9, L0) == 0.0);
  CHECK(cord.max_stiffness(L0) == Approx(2.0 * 500.0 / 5.0).epsilon(1e-14));
  for (double L : {4.5, 5.0, 5.05, 5.1, 5.3, 5.75})
    CHECK(cord.energy(L, L0) ==
          Approx(L >= L0 ? integrate_force(cord, L0, L0, L) : 0.0).margin(1e-9));
}

// MAT_071 is elastic (LS-DYNA manual, *MAT_CABLE_DISCRETE_BEAM: no unloading curve, no
// hysteresis), so an element of calib/fe's CableSet driven out to 15 % strain and back must
// retrace the loading curve: at every length the unloading force equals the loading force, and
// the work it accumulates over the closed cycle (the set's trapezoidal bookkeeping) returns to
// zero. The length grid hits the curve's kinks (L = 5.1 at 2 % strain, L0 = 5 at 0), so the
// trapezoidal work of this piecewise-linear force is exact and only round-off remains.
TEST_CASE("cable law: a CableSet element unloaded from 15 % strain retraces its loading curve",
          "[cords][law]") {
  CableLaw<double> law{250.0, 2.0};
  law.curve_strain = {0.0, 0.02, 0.1};
  law.curve_stress = {0.0, 10.0, 18.0};
  calib::fe::Nodes nodes;
  nodes.add(0, 0, 0);
  const auto end = nodes.add(5.0, 0, 0);
  calib::fe::CableSet set("cord", law, 1.1e-3);
  set.add(nodes, 0, end);
  set.reset_history();
  calib::fe::EnergyIncrement de;
  auto at = [&](double L) {  // the force of one cycle at length L (end node moved there)
    for (auto& f : nodes.f) std::fill(f.begin(), f.end(), 0.0);
    nodes.x[0][end] = L;
    set.add_forces(nodes, 0.0, 0.0, de);
    CHECK(nodes.f[0][end] == Approx(-set.force(0)).epsilon(1e-15));  // pulls the end back
    return set.force(0);
  };
  const int n = 300;  // 0.0025 mm steps from 5.0 to 5.75
  std::vector<double> up(n + 1);
  for (int i = 0; i <= n; ++i) up[i] = at(5.0 + 0.0025 * i);
  const double peak_energy = set.internal_energy();
  CHECK(up[n] == Approx(2.0 * (18.0 + 100.0 * 0.05)).epsilon(1e-12));  // extrapolated last segment
  for (int i = n; i >= 0; --i) CHECK(at(5.0 + 0.0025 * i) == Approx(up[i]).margin(1e-12));
  at(4.9);  // slack below L0
  CHECK(set.force(0) == 0.0);
  CHECK(peak_energy == Approx(law.energy(5.75, 5.0)).epsilon(1e-12));
  CHECK(std::abs(set.internal_energy()) <
        1e-12 * peak_energy);  // nothing dissipated over the cycle
  CHECK(de.internal == Approx(set.internal_energy()).margin(1e-12));
}

TEST_CASE("cable law: ceres::Jet flows through force and energy", "[cords][law]") {
  using J = ceres::Jet<double, 2>;
  const CableLaw<J> cord{J(250.0, 0), J(3.0, 1)};
  const double L0 = 8.0;
  const J F = cord.force(J(8.8), J(L0));
  CHECK(F.a == Approx(75.0).epsilon(1e-14));
  CHECK(F.v[0] == Approx(3.0 * 0.1).epsilon(1e-14));    // dF/dE = CA strain
  CHECK(F.v[1] == Approx(250.0 * 0.1).epsilon(1e-14));  // dF/dCA = E strain
  const J W = cord.energy(J(8.8), J(L0));
  CHECK(W.a == Approx(0.5 * 75.0 * 0.8).epsilon(1e-13));
  CHECK(W.v[0] == Approx(0.5 * 3.0 * 0.01 * L0).epsilon(1e-13));  // W = E CA L0 eps^2 / 2
}
