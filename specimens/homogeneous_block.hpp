// FE homogeneous specimen: a small hex block driven through a homogeneous uniaxial, equibiaxial
// or planar (pure-shear) deformation, quasi-static by explicit dynamics, returning nominal
// stress vs stretch. It is the FE twin of the closed-form responses in models/homogeneous.hpp:
// the calibration loop is checked against the direct fits (calib/fit/curve_fit.hpp) through it,
// at a cost of milliseconds per curve (serac's material-point drivers as the cheapest residual,
// docs/design.md).
//
// Model (one octant by symmetry): the block [0,L]^3 has symmetry planes x = 0, y = 0, z = 0
// (normal DOF fixed) and
//   uniaxial     face x = L moves in x; y = L and z = L free        -> (l, s, s)
//   equibiaxial  x = L moves in x and y = L moves in y equally      -> (l, l, s)
//   planar       x = L moves in x; y = L fixed in y; z = L free      -> (l, 1, s)
// All Gauss points see the same F, so one element is exact (no mesh error) and `cells` > 1 only
// checks that. Loading: fe::smooth_ramp (no start shock) over `ramp_fraction` of the run, run
// time = `transits` shear-wave transits L / sqrt(G / rho): the inertia error of the lateral
// motion falls like (transit / run time)^2, ~1e-4 at the default 100 transits.
// Nominal stress = -reaction on the fixed face x = 0 / (L^2): the fixed face carries no inertia
// of the prescribed acceleration (hex_uniaxial_test.cpp: the driven face does, ~1 % in the ramp).
// Stretch = current length of the block's x = L edge node / L, at the force's time level.
//
// Example:
//   calib::specimens::BlockSetup s{.mode = calib::models::Mode::uniaxial, .stretch_end = 3.0};
//   auto r = calib::specimens::simulate_homogeneous_block(calib::models::MaterialSet{}, s);
//   double P = r.stress_at(2.0);   // MPa, linear interpolation
#pragma once

#include "models/homogeneous.hpp"
#include "models/material_set.hpp"

#include <vector>

namespace calib::specimens {

struct BlockSetup {
  models::Mode mode = models::Mode::uniaxial;
  double stretch_end = 2.0;    // > 1 tension, < 1 compression (uniaxial/planar/equibiaxial alike)
  double length = 1.0;         // mm, edge of the cube
  int cells = 1;               // per edge
  double transits = 100.0;     // run time in shear-wave transits
  double ramp_fraction = 0.1;  // of the run time, smooth velocity ramp
  int output_points = 60;      // curve samples over the run
};

struct BlockResult {
  std::vector<double> stretch;  // increasing
  std::vector<double> stress;   // nominal (1st PK) in x, MPa
  std::vector<double> time;     // ms, of each point (the loading is monotonic in time)
  long steps = 0;
  double wall_seconds = 0.0;
  double kinetic_internal_max = 0.0;  // KE / IE after the ramp (quasi-static check)
  // Linear interpolation (clamped) on the recorded curve.
  double stress_at(double lambda) const;
};

// Prony terms of the material (models/prony.hpp) run on the model's own clock.
// Throws std::invalid_argument for a bad setup (stretch_end <= 0 or == 1, cells < 1, ...) and
// fe::SimulationFailure when the run fails (element inversion, non-finite state).
BlockResult simulate_homogeneous_block(const models::MaterialSet& material,
                                       const BlockSetup& setup);

}  // namespace calib::specimens
