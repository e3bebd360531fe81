// The quasi-static guard of the virtual laboratory: whether a run of a quasi-static test stayed
// quasi-static, and if not from which strain on (quasi_static.cpp). specimens::simulate() judges
// every quasi-static curve (RunStats::verdict); impacts are dynamic and carry the default
// verdict; the static path adds its own criteria (Newton failure, an indefinite tangent).
//
// Example:
//   auto v = calib::specimens::judge_quasi_static(strain, stress, ke_ie, 0.40);
//   if (!v.quasi_static) std::cerr << to_string(v.reason) << " at " << v.lost_at_strain << "\n";
#pragma once

#include "models/material_set.hpp"

#include <string>
#include <vector>

namespace calib::specimens {

// Whether a quasi-static run stayed quasi-static, and if not from which output point on
// (judge_quasi_static below; impacts are dynamic and always carry the default verdict).
enum class QuasiStaticLoss {
  none,
  kinetic_energy,      // excess KE / IE above QuasiStaticLimits::kinetic_internal
  load_drop,           // nominal stress fell while the strain rose (the homogeneous response rises)
  newton_failure,      // static path: a load step could not be converged (the curve ends there)
  tangent_indefinite,  // static path: the tangent lost positive definiteness (set by
                       // calib/fe/static's check)
  // A rubber-only specimen between frictionless walls, whose fundamental state is homogeneous:
  // the nominal stress left the homogeneous closed form (models/homogeneous.hpp) by more than
  // QuasiStaticLimits::homogeneous_path, i.e. the run follows a bifurcated branch
  // (docs/prism-bifurcation.md), which can rise and stay slow, so that neither criterion above sees
  // it.
  left_homogeneous_path,
};
const char* to_string(QuasiStaticLoss l);

struct QuasiStaticVerdict {
  bool quasi_static = true;
  QuasiStaticLoss reason = QuasiStaticLoss::none;
  double lost_at_strain =
      0.0;             // nominal strain of the first output point at which the criterion trips
  std::string detail;  // the measured value against its limit, human-readable
  // Records a loss at `strain` unless an earlier one (smaller strain) is already recorded: the
  // verdict names the first criterion that trips along the loading.
  void lose(QuasiStaticLoss why, double strain, std::string what);
};

// Limits of judge_quasi_static(), with their measured margins (Table 1 material,
// `calib simulate <test> --json`, tests/specimens/quasi_static_guard_test.cpp prints them):
//   kinetic_internal 0.02 (RunStats::kinetic_internal_max's measure: KE of the velocity minus the
//     prescribed affine field, over IE, sampled every 10 steps; here the largest sample of each
//     output bin). Setup::fast runs: tension_x 0.0086 (2.3x below), tension_y 0.0016,
//     compression_prism 0.0019, compression_cylinder 0.0018 (>= 10x below); tension_x's 0.0086
//     goes with a curve within 2 % of the 0.5 m/s one. Dynamic runs: tension_x at 20 m/s (4-transit
//     ramp) 0.032 with its curve 5-8 % above the quasi-static one at 4-10 % strain; the rubber-only
//     frictionless prism (C10 0.8, C01 3.1, nu 0.495, split) at 0.5 m/s 0.064 overall and 0.021 at
//     the first output point that leaves the homogeneous closed form (48.2 %: 26 % below it).
//   load_drop 0.02: the nominal stress at a point below (1 - 0.02) x the largest one before it,
//     from load_drop_from x max strain on, and not back at that peak within the next
//     load_drop_points points. Measured noise: Setup::fast curves of the four tests never fall
//     below their running peak at 81 points; the frictional prism at A1 0, A2 6.8
//     (fits/table1.json's start) sampled at 401 points dips 1.06 % at 61 % strain (side nodes
//     folding onto the platen) and is above the peak again at the next point. The frictionless
//     prism of the dynamic case above falls 21 % and stays down. Every quasi-static test here has a
//     homogeneous response that rises monotonically with strain (Mooney-Rivlin with Drucker-stable
//     constants, tension-only cords), so a sustained fall is the specimen giving way (buckling,
//     a bifurcated or inertial state), not the material. Against the running maximum, not the
//     previous point: a bin-to-bin wiggle of an explicit curve (time-averaged bins, ~1e-4 of the
//     value) never accumulates into 2 %, while a real fall does within a few points.
struct QuasiStaticLimits {
  double kinetic_internal = 0.02;
  double load_drop = 0.02;
  double load_drop_from = 0.10;  // fraction of the run's max strain (the ramp's transient before)
  int load_drop_points = 2;      // a fall must last this many more output points (or to the end)
  // |stress / closed form - 1| beyond which a frictionless rubber-only compression run has left
  // its homogeneous path (judged from load_drop_from x max strain on). On the path the explicit
  // prism and cylinder agree with the closed form to 0.12 % and 0.6 %
  // (docs/verification-matrix.md); past the bifurcation they fall 10-40 % below it.
  double homogeneous_path = 0.02;
};

// The verdict of a quasi-static curve (columns strain, stress and, for the KE criterion,
// `ke_ie`: per output point the largest excess KE / IE sampled in its bin; empty = not judged).
QuasiStaticVerdict judge_quasi_static(const std::vector<double>& strain,
                                      const std::vector<double>& stress,
                                      const std::vector<double>& ke_ie, double max_strain,
                                      const QuasiStaticLimits& limits = {});

// A rubber-only specimen between frictionless walls: the verdict loses
// left_homogeneous_path at the first output point (from load_drop_from x max_strain on) whose
// nominal stress is more than limits.homogeneous_path off the homogeneous uniaxial compression
// of the law (models/homogeneous.hpp; strain = compression, stress positive). With Prony terms
// the path is the viscoelastic material point's (models/viscoelastic_point.hpp) over the points'
// times on the Prony clock, `prony_time` (ms, one per point, increasing).
void judge_homogeneous_path(const models::MaterialSet& material, double max_strain,
                            const std::vector<double>& strain, const std::vector<double>& stress,
                            QuasiStaticVerdict& verdict,
                            const std::vector<double>& prony_time = {});

}  // namespace calib::specimens
