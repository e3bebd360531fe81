// The contact-history definitions of the plate impact (validation/plate_impact_contact.hpp) on
// hand-made traces, against results worked out by hand from the definitions.
#include "validation/plate_impact_contact.hpp"

#include <catch2/catch.hpp>

using namespace calib::specimens;

TEST_CASE("contact intervals: separations under 0.02 ms merge, blips under 0.02 ms drop",
          "[plate_impact][contact]") {
  // 0.10-0.20 and 0.21-0.60 are 0.01 ms apart (merged); 0.90-0.905 lasts 0.005 ms (dropped);
  // 0.70-0.75 is 0.10 ms after 0.60 and lasts 0.05 ms (kept).
  const Intervals raw = {{0.10, 0.20}, {0.21, 0.60}, {0.70, 0.75}, {0.90, 0.905}};
  const Intervals iv = merge_contact_intervals(raw);
  REQUIRE(iv.size() == 2);
  CHECK(iv[0].first == 0.10);
  CHECK(iv[0].second == 0.60);
  CHECK(iv[1].first == 0.70);
  CHECK(iv[1].second == 0.75);
}

TEST_CASE("force intervals: 0.02 ms window means above 10 % of the largest",
          "[plate_impact][contact]") {
  // One sample every 1/64 ms (binary-exact times): windows of two samples. 100 N from 0.125 to
  // 0.375 ms, 5 N (below 10 % of 100) elsewhere: the windows starting 0.125 ... 0.34375 are the
  // phase, which ends where the first window below the threshold starts, 0.375.
  std::vector<std::pair<double, double>> trace;
  for (int k = 0; k < 48; ++k) trace.emplace_back(k / 64.0, (k >= 8 && k < 24) ? 100.0 : 5.0);
  double peak = 0.0;
  const Intervals iv = force_intervals(trace, peak);
  CHECK(peak == 100.0);
  REQUIRE(iv.size() == 1);
  CHECK(iv[0].first == 0.125);
  CHECK(iv[0].second == 0.375);
}

TEST_CASE("contact phases: penetration-weighted centre and friction impulses by the trapezoid rule",
          "[plate_impact][contact]") {
  // Two contact samples in [0, 1]: weights 1 at (10, 0) and 3 at (30, 4): centre (25, 3).
  const std::vector<WhereSample> where = {{0.5, 10.0, 0.0, 1.0},
                                          {0.6, 90.0, 12.0, 3.0},
                                          {2.0, 1000.0, 1000.0, 1.0}};  // outside the phase
  // Samples every 0.01 ms over 0..1 ms: constant normal force 2 N in z and tangential 1 N in x
  // (impulses 2 and 1 N ms); friction energy 0.3 -> 0.8 mJ (work 0.5); the whole normal force
  // sticking for k < 50, none after (trapezoid: 0.49 x 2 + 0.01 x 1 = 0.99 of 2 N ms); slip
  // weight 4 over normal 2 at every sample (slip speed 2 m/s at both ends).
  std::vector<FrictionSample> fr;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    fr.push_back({t, {0, 0, 2.0}, {1.0, 0, 0}, k < 50 ? 2.0 : 0.0, 2.0, 4.0, 0.3 + 0.005 * k});
  }
  const std::vector<ContactPhase> ph = contact_phases({{0.0, 1.0}}, where, fr);
  REQUIRE(ph.size() == 1);
  CHECK(ph[0].centre[0] == Approx(25.0));
  CHECK(ph[0].centre[1] == Approx(3.0));
  CHECK(ph[0].normal_impulse == Approx(2.0));
  CHECK(ph[0].tangential_impulse == Approx(1.0));
  CHECK(ph[0].friction_work == Approx(0.5));
  CHECK(ph[0].stick_share == Approx(0.99 / 2.0));
  CHECK(ph[0].slip_speed_start == Approx(2.0));
  CHECK(ph[0].slip_speed_end == Approx(2.0));
}
