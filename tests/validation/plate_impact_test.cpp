// [KM07] section 7: tyre ribbon on the clamped aluminium plate (validation/plate_impact.hpp).
// Default suite: model bookkeeping and a 0.05 ms run; [validation]: the full 135 m/s, 3.5 ms
// event with the Done-when checks (energy balance < 2 %, penetration < 5 % of t) and the paper
// comparison printed.
#include "validation/plate_impact.hpp"
#include "validation/plate_impact_report.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <iostream>

using namespace calib;
using specimens::PlateImpactSetup;

TEST_CASE("plate impact model: masses, impact energy, mesh, clamped edges", "[plate_impact]") {
  const PlateImpactSetup s = PlateImpactSetup::paper();
  specimens::PlateImpactModel b = specimens::build_plate_impact(models::MaterialSet{}, s);
  const fe::Nodes& n = b.model.nodes();
  // Section 7.1: 28 g ribbon; KE = 1/2 0.028 kg 135^2 = 255.15 J (table 9 row 43).
  CHECK(b.ribbon_mass == Approx(28.0).epsilon(0.01));
  CHECK(b.kinetic_energy0 == Approx(0.5 * 28.0 * 135.0 * 135.0).epsilon(0.01));
  CHECK(1e-3 * b.kinetic_energy0 == Approx(255.15).epsilon(0.01));
  // Plate: 260 x 260 x 1.6 mm at 2700 kg/m^3 (assumed, docs/theory.md 10.7) = 292.0 g.
  CHECK(b.plate_mass == Approx(2.7e-3 * 260.0 * 260.0 * 1.6).epsilon(1e-9));
  // Fig. 11 / section 7.2: 24 x 6 x 18 hexes of 2.5 x 2.5 x 1.65 mm; 40 x 40 shells of 6.5 mm.
  CHECK(b.hexes.size() == 24u * 6u * 18u);
  CHECK(b.ribbon_nodes.size() == 25u * 7u * 19u);
  CHECK(b.quads.size() == 1600u);
  CHECK(b.plate_nodes.size() == 41u * 41u);
  CHECK(b.clamped.size() == 160u);
  CHECK(n.size() == b.ribbon_nodes.size() + b.plate_nodes.size());
  CHECK(b.slaves.size() == 25u * 7u * 19u - 23u * 5u * 17u);
  CHECK(b.rubber_volume == Approx(60.0 * 15.0 * 29.7).epsilon(1e-9));
  // Cords: 18.43 deg, 8 layers, one cell (2.5 mm) apart in y.
  CHECK(b.cord_angle_deg == Approx(18.435).margin(0.01));
  REQUIRE(b.cords != nullptr);
  CHECK(b.cords->size() % 8 == 0);
  // Velocity along the ribbon axis at 30 deg to the plate, down and towards +X.
  CHECK(b.direction[0] == Approx(std::cos(std::numbers::pi / 6)));
  CHECK(b.direction[2] == Approx(-0.5));
  // Ribbon above the plate (lowest node `gap` over the upper face), centroid over the centre.
  double zmin = 1e300, cx = 0, cy = 0;
  for (fe::Index i : b.ribbon_nodes) {
    zmin = std::min(zmin, n.X[2][i]);
    cx += n.X[0][i] / b.ribbon_nodes.size();
    cy += n.X[1][i] / b.ribbon_nodes.size();
  }
  CHECK(zmin == Approx(0.8 + s.gap));
  // Aim::trajectory: the centroid's line of flight meets the upper face Z = 0.8 at X = 0.
  const double cz = [&] {
    double z = 0;
    for (fe::Index i : b.ribbon_nodes) z += n.X[2][i] / b.ribbon_nodes.size();
    return z;
  }();
  CHECK(cx + (cz - 0.8) * b.direction[0] / -b.direction[2] == Approx(0.0).margin(1e-9));
  CHECK(cy == Approx(0.0).margin(1e-9));
  // Gauge elements (Fig. 12): centres (3.25, -3.25), (3.25, 3.25), (29.25, -3.25), (29.25, 3.25).
  const double expect[4][2] = {{3.25, -3.25}, {3.25, 3.25}, {29.25, -3.25}, {29.25, 3.25}};
  for (int g = 0; g < 4; ++g) {
    const fe::Quad& q = b.quads[static_cast<std::size_t>(b.gauge_elements[g])];
    double x = 0, y = 0;
    for (fe::Index i : q) x += 0.25 * n.X[0][i], y += 0.25 * n.X[1][i];
    CHECK(x == Approx(expect[g][0]));
    CHECK(y == Approx(expect[g][1]));
    CHECK(130.0 - x == Approx(g < 2 ? 126.75 : 100.75));
  }
}

TEST_CASE(
    "plate impact: 0.05 ms of the 135 m/s event balances energy and keeps the ribbon out of the "
    "plate",
    "[plate_impact]") {
  PlateImpactSetup s = PlateImpactSetup::paper();
  s.t_end = 0.05;
  s.vtu_times.clear();
  const auto r = specimens::run_plate_impact(models::MaterialSet{}, s);
  INFO("steps " << r.steps << ", dt " << r.dt_first << " / " << r.dt_smallest << " ms, wall "
                << r.wall_seconds << " s");
  INFO("energy error " << r.energy_error << ", penetration " << r.max_penetration_ratio);
  CHECK(r.first_contact > 0.0);
  CHECK(r.first_contact < 0.01);
  CHECK(!r.contact_intervals.empty());
  CHECK(r.energy_error < 0.02);
  CHECK(r.max_penetration_ratio < 0.05);
  CHECK(r.history.ie_ribbon.back() > 0.0);
  CHECK(r.history.sliding.back() >= 0.0);
}

TEST_CASE("plate impact: the full 135 m/s, 3.5 ms event of section 7.3 against the paper",
          "[plate_impact][validation]") {
  const auto r = specimens::run_plate_impact(models::MaterialSet{}, PlateImpactSetup::paper());
  std::cout << specimens::plate_impact_report(r) << std::endl;
  // Energy balance error < 2 % over the impact, penetration < 5 % of t.
  CHECK(r.energy_error < 0.02);
  CHECK(r.max_penetration_ratio < 0.05);
  // The last sample is the force evaluation at t^n = 3.5 ms - dt (fe::Model::output_time()).
  CHECK(r.history.t.back() == Approx(3.5).margin(1e-3));
}
