// [KM07] section 7.4 studies and the section 8 full-scale case (validation/plate_impact.hpp).
// Default suite: the study definitions, the full-scale model bookkeeping, and the study table of
// two 0.05 ms runs; [validation]: the full-scale run (about 5 ms of a 1.335 kg fragment).
#include "validation/full_scale.hpp"
#include "validation/plate_impact_report.hpp"
#include "validation/plate_impact_study.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <numbers>

using namespace calib;
using specimens::PlateImpactSetup;

TEST_CASE("plate impact study: the runs of section 7.4", "[plate_impact]") {
  const auto v =
      specimens::plate_impact_study_setups(specimens::Study::velocity, PlateImpactSetup::paper());
  REQUIRE(v.size() == 4u);
  const double vel[4] = {55, 75, 95, 135};  // 7.4.1
  for (int k = 0; k < 4; ++k) {
    CHECK(v[k].velocity == vel[k]);
    CHECK(v[k].friction == 0.778);
    CHECK(v[k].angle_deg == 30.0);
  }
  const auto f =
      specimens::plate_impact_study_setups(specimens::Study::friction, PlateImpactSetup::paper());
  REQUIRE(f.size() == 3u);
  const double mu[3] = {0.6, 0.778, 0.95};  // 7.4.2
  for (int k = 0; k < 3; ++k) {
    CHECK(f[k].friction == mu[k]);
    CHECK(f[k].velocity == 135.0);
  }
}

TEST_CASE("full-scale case (section 8): fragment, cords and the assumed panel", "[plate_impact]") {
  const PlateImpactSetup s = PlateImpactSetup::full_scale();
  models::MaterialSet m;
  m.cord_area = 3.0 * 28.572 / 9.365;  // Eq. 6: beta = 3.051, area 9.15 mm^2
  specimens::PlateImpactModel b = specimens::build_plate_impact(m, s);
  // Section 8: 1.335 kg; 7.46 x 7.2 x 3.5 mm hexes; 7 cord layers at ~17.7 deg (ours 17.83).
  CHECK(b.ribbon_mass == Approx(1335.0).epsilon(0.01));
  CHECK(b.hexes.size() == 57u * 14u * 8u);
  CHECK(b.rubber_volume == Approx(57 * 7.46 * 14 * 7.2 * 28.0).epsilon(1e-9));
  CHECK(b.cord_angle_deg ==
        Approx(std::atan(7.2 / (3 * 7.46)) * 180 / std::numbers::pi).margin(1e-6));
  CHECK(b.cord_angle_deg == Approx(17.7).margin(0.2));
  REQUIRE(b.cords != nullptr);
  CHECK(b.cords->size() % 7 == 0);
  // KE = 1/2 1.335 kg 114^2 = 8675 J.
  CHECK(1e-3 * b.kinetic_energy0 == Approx(0.5 * 1.335 * 114.0 * 114.0).epsilon(0.01));
  // Assumed panel: 600 x 400 x 2 mm at 2700 kg/m^3, 96 x 64 shells, all edges clamped.
  CHECK(b.quads.size() == 96u * 64u);
  CHECK(b.plate_mass == Approx(2.7e-3 * 600.0 * 400.0 * 2.0).epsilon(1e-9));
  CHECK(b.clamped.size() == 2u * 97u + 2u * 63u);
  // Flat face down (ImpactPlane::depth): the fragment's lowest node `gap` over the upper face.
  const fe::Nodes& n = b.model.nodes();
  double zmin = 1e300;
  for (fe::Index i : b.ribbon_nodes) zmin = std::min(zmin, n.X[2][i]);
  CHECK(zmin == Approx(1.0 + s.gap));
}

TEST_CASE("plate impact: ribbon_refined(2) keeps the ribbon, its mass and its cord lines",
          "[plate_impact]") {
  const PlateImpactSetup s = PlateImpactSetup::paper(), f = s.ribbon_refined(2);
  CHECK(f.ribbon_nx == 48);
  CHECK(f.ribbon_ny == 12);
  CHECK(f.ribbon_nz == 36);
  CHECK(f.ribbon_dz == Approx(0.825));
  CHECK(f.cord_stride == 6);
  const models::MaterialSet m;
  const specimens::PlateImpactModel a = specimens::build_plate_impact(m, s),
                                    b = specimens::build_plate_impact(m, f);
  CHECK(b.hexes.size() == 8 * a.hexes.size());
  CHECK(b.rubber_volume == Approx(a.rubber_volume).epsilon(1e-12));
  CHECK(b.ribbon_mass == Approx(28.0).epsilon(1e-9));
  CHECK(b.cord_angle_deg == Approx(a.cord_angle_deg).margin(1e-12));
  // The same cord lines cut into twice as many cables (per layer 48 of 7.906 mm -> 96 of
  // 3.953 mm: both grids end a line on the same node), so the same cord length and volume fraction.
  CHECK(b.cords->size() == 2 * a.cords->size());
  CHECK(b.cord_length == Approx(a.cord_length).epsilon(1e-12));
  CHECK(b.volume_fraction == Approx(a.volume_fraction).epsilon(1e-12));
  CHECK_THROWS(s.ribbon_refined(0));
}

TEST_CASE("plate impact study table: two 0.05 ms runs, the paper's statements beside them",
          "[plate_impact]") {
  PlateImpactSetup base = PlateImpactSetup::paper();
  base.t_end = 0.05;
  base.vtu_times.clear();
  auto setups = specimens::plate_impact_study_setups(specimens::Study::friction, base);
  setups.resize(2);
  std::vector<specimens::PlateImpactResult> runs;
  for (const auto& s : setups)
    runs.push_back(specimens::run_plate_impact(models::MaterialSet{}, s));
  const std::string md =
      specimens::plate_impact_study_md(specimens::Study::friction, runs, {1.0, 2.0});
  CHECK(md.find("| mu 0.600 |") != std::string::npos);
  CHECK(md.find("| mu 0.778 |") != std::string::npos);
  CHECK(md.find("Maximum plastic strains 0.028 and 0.023") != std::string::npos);  // 7.4.2, quoted
  // Sliding = friction work + penalty part (LS-DYNA's SLEOUT split).
  for (const auto& r : runs) {
    CHECK(r.sliding_end == Approx(r.friction_end + r.normal_end));
    CHECK(r.friction_end > 0.0);
    CHECK(r.impulse[2] > 0.0);  // the plate pushes the ribbon up (+Z)
    CHECK(r.pitch0_deg == Approx(30.0).margin(1e-6));
  }
  // More friction, more friction work over the same 0.05 ms.
  CHECK(runs[1].friction_end > runs[0].friction_end);
  const nlohmann::json j = specimens::plate_impact_study_json(specimens::Study::friction, runs);
  REQUIRE(j["runs"].size() == 2u);
  for (const char* key :
       {"contact_intervals_ms", "energy_J", "peak_strain", "max_plastic_strain_distal",
        "max_plastic_strain_near", "energy_error", "wall_s"})
    CHECK(j["runs"][0].contains(key));
  const std::string rep = specimens::plate_impact_report(runs[0]);
  CHECK(rep.find("of which friction work") != std::string::npos);
  CHECK(rep.find("dynasupport.com") != std::string::npos);
}

TEST_CASE("full-scale case (section 8): 5 ms of the 114 m/s fragment on the assumed panel",
          "[plate_impact][validation]") {
  // Measured (one thread): ~42 s CPU; energy error 0.025 %, penetration 8.88 % of the 2 mm panel
  // at SLSFAC 0.2 (the fragment's nodes are ~20 times heavier than the ribbon's), flat face down
  // (full_scale()). Without the contact's convex-edge gap fallback one slave is missed by the
  // search for 28 cycles and sinks 38 % of t (docs/validation-plate-impact.md, "Full-scale case").
  PlateImpactSetup s = PlateImpactSetup::full_scale();
  s.vtu_times.clear();
  models::MaterialSet m;
  m.cord_area = 3.0 * 28.572 / 9.365;  // Eq. 6
  const auto r = specimens::run_plate_impact(m, s);
  std::cout << specimens::full_scale_report(r, 28.572 / 9.365, r.wall_seconds) << std::endl;
  CHECK(r.energy_error < 0.02);
  CHECK(r.max_penetration_ratio < 0.15);
  CHECK(r.ie_plate_end > 0.0);
  CHECK(r.sliding_end > 0.0);
  CHECK(r.ke_ribbon_end < r.kinetic_energy0);
}
