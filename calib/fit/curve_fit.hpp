// Direct fits of Mooney-Rivlin constants to homogeneous test curves, no finite elements:
// what LS-DYNA's MAT_027 curve fit and Abaqus's "evaluate material" do, and more.
//
//   Method::lsdyna  LS-DYNA's own procedure (docs/theory.md 1.4): unconstrained linear least
//                   squares of A, B on the incompressible uniaxial nominal-stress law
//                   P = A*2(l - l^-2) + B*2(1 - l^-3), absolute residuals. Uniaxial curves only.
//   Method::ceres   a Ceres trust-region fit over any mix of uniaxial / equibiaxial / planar
//                   curves, per-curve weights, optional bounds, optional compressible MAT_027
//                   responses (nu given), and an optional Drucker constraint: the constants are
//                   then confined to the stable cone of (C10, C01) (models/drucker.hpp), by
//                   writing (C10, C01) = u1 r1 + u2 r2 with u >= 0 and r1, r2 its boundary rays.
//
// Example:
//   CurveData d{models::Mode::uniaxial, "treloar", stretch, stress};
//   CurveFitResult r = fit_mooney_rivlin({d}, CurveFitOptions{});   // r.A1, r.A2, r.r2[0]
#pragma once

#include "models/homogeneous.hpp"

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace calib::fit {

struct CurveData {
  models::Mode mode = models::Mode::uniaxial;
  std::string label;            // file name, for messages and reports
  std::vector<double> stretch;  // loading-direction stretch
  std::vector<double> stress;   // nominal (1st Piola-Kirchhoff) stress, MPa
  double weight = 1.0;          // multiplies the curve's residuals
};

struct CurveFitOptions {
  enum class Method { lsdyna, ceres };
  Method method = Method::ceres;
  std::optional<double> nu;  // compressible MAT_027 responses at this PR; incompressible if empty
  bool stable = false;       // confine (A1, A2) to the Drucker-stable cone (ceres only)
  double lower[2] = {-std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()};
  double upper[2] = {std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::infinity()};
  bool relative = false;         // residuals relative to the measured stress (ceres only)
  double start[2] = {0.0, 1.0};  // initial A1, A2 (ceres only), MPa
};

struct CurveFitResult {
  double A1 = 0.0, A2 = 0.0;  // = LS-DYNA A, B = C10, C01, MPa
  std::vector<double> r2;     // coefficient of determination per curve, input order
  std::vector<double> rms;    // root-mean-square stress residual per curve, MPa
  double cost = 0.0;          // 1/2 sum of squared (weighted) residuals
  int iterations = 0;
  bool converged = true;
  std::string message;
};

// Throws std::invalid_argument for inconsistent options (e.g. lsdyna with a non-uniaxial curve,
// lower > upper, stable together with bounds).
CurveFitResult fit_mooney_rivlin(const std::vector<CurveData>& curves,
                                 const CurveFitOptions& options);

// Nominal stress of a fitted set in a curve's mode at the curve's stretches.
std::vector<double> predicted_stress(const CurveData& curve, double A1, double A2,
                                     std::optional<double> nu);

}  // namespace calib::fit
