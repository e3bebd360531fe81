#include "calib/fit/curve_fit.hpp"

#include "models/drucker.hpp"
#include "models/mooney_rivlin.hpp"

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace calib::fit {
namespace {

// Nominal stress of the two-term Mooney-Rivlin law in a homogeneous mode, for any scalar type.
template <class T>
T model_stress(models::Mode mode, const T& a1, const T& a2, double lambda,
               std::optional<double> nu) {
  if (!nu) return models::nominal_stress_incompressible(mode, a1, a2, T(lambda));
  const models::MooneyRivlin027<T> law{a1, a2, T(*nu)};
  return models::homogeneous_compressible(mode, law, T(lambda)).P;
}

// One measured point. The parameter block is either (A1, A2) or, under the Drucker constraint,
// the cone coordinates (u1, u2) with (A1, A2) = u1 r1 + u2 r2.
struct PointResidual {
  models::Mode mode;
  double lambda, stress, scale;
  std::optional<double> nu;
  bool cone;
  double r1[2], r2[2];

  template <class T> bool operator()(const T* p, T* residual) const {
    T a1 = p[0], a2 = p[1];
    if (cone) {
      a1 = p[0] * r1[0] + p[1] * r2[0];
      a2 = p[0] * r1[1] + p[1] * r2[1];
    }
    residual[0] = (model_stress(mode, a1, a2, lambda, nu) - T(stress)) * T(scale);
    return true;
  }
};

void fill_statistics(const std::vector<CurveData>& curves, std::optional<double> nu,
                     CurveFitResult& r) {
  r.r2.clear();
  r.rms.clear();
  for (const auto& c : curves) {
    const auto p = predicted_stress(c, r.A1, r.A2, nu);
    double mean = 0.0;
    for (double s : c.stress) mean += s;
    mean /= static_cast<double>(c.stress.size());
    double ss_res = 0.0, ss_tot = 0.0;
    for (std::size_t i = 0; i < c.stress.size(); ++i) {
      ss_res += (c.stress[i] - p[i]) * (c.stress[i] - p[i]);
      ss_tot += (c.stress[i] - mean) * (c.stress[i] - mean);
    }
    r.r2.push_back(ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 0.0);
    r.rms.push_back(std::sqrt(ss_res / static_cast<double>(c.stress.size())));
  }
}

// LS-DYNA's MAT_027 fit: unconstrained linear least squares on the uniaxial basis
// phi1 = 2(l - l^-2), phi2 = 2(1 - l^-3) (docs/theory.md 1.4), solved by a rank-revealing QR
// rather than the normal equations (same minimiser, better conditioned).
CurveFitResult fit_lsdyna(const std::vector<CurveData>& curves) {
  Eigen::Index n = 0;
  for (const auto& c : curves) {
    if (c.mode != models::Mode::uniaxial)
      throw std::invalid_argument(
          c.label + ": --method lsdyna fits uniaxial curves only (LS-DYNA MAT_027 card 2)");
    n += static_cast<Eigen::Index>(c.stretch.size());
  }
  Eigen::MatrixXd M(n, 2);
  Eigen::VectorXd y(n);
  Eigen::Index row = 0;
  for (const auto& c : curves)
    for (std::size_t i = 0; i < c.stretch.size(); ++i, ++row) {
      double phi1, phi2;
      models::incompressible_basis(models::Mode::uniaxial, c.stretch[i], phi1, phi2);
      M(row, 0) = phi1;
      M(row, 1) = phi2;
      y[row] = c.stress[i];
    }
  const Eigen::Vector2d ab = M.colPivHouseholderQr().solve(y);
  CurveFitResult r;
  r.A1 = ab[0];
  r.A2 = ab[1];
  r.cost = 0.5 * (M * ab - y).squaredNorm();
  r.iterations = 1;
  r.message = "linear least squares (LS-DYNA MAT_027 procedure)";
  fill_statistics(curves, std::nullopt, r);
  return r;
}

CurveFitResult fit_ceres(const std::vector<CurveData>& curves, const CurveFitOptions& o) {
  double r1[2] = {1.0, 0.0}, r2[2] = {0.0, 1.0};
  double p[2] = {o.start[0], o.start[1]};
  if (o.stable) {
    const auto [t1, t2] = models::stable_cone_angles();
    r1[0] = std::cos(t1), r1[1] = std::sin(t1);
    r2[0] = std::cos(t2), r2[1] = std::sin(t2);
    // Start at the cone coordinates of the requested start, clipped into the cone.
    const double det = r1[0] * r2[1] - r1[1] * r2[0];
    p[0] = std::max(0.0, (o.start[0] * r2[1] - o.start[1] * r2[0]) / det);
    p[1] = std::max(0.0, (r1[0] * o.start[1] - r1[1] * o.start[0]) / det);
    if (p[0] + p[1] == 0.0) p[0] = p[1] = 1.0;
  }

  ceres::Problem problem;
  for (const auto& c : curves)
    for (std::size_t i = 0; i < c.stretch.size(); ++i) {
      double scale = c.weight;
      if (o.relative) {
        if (c.stress[i] == 0.0) continue;  // the reference state carries no relative information
        scale /= std::abs(c.stress[i]);
      }
      // Ceres 2.1 takes ownership through raw pointers: release() hands it over explicitly.
      auto functor = std::make_unique<PointResidual>(PointResidual{c.mode,
                                                                   c.stretch[i],
                                                                   c.stress[i],
                                                                   scale,
                                                                   o.nu,
                                                                   o.stable,
                                                                   {r1[0], r1[1]},
                                                                   {r2[0], r2[1]}});
      auto cost =
          std::make_unique<ceres::AutoDiffCostFunction<PointResidual, 1, 2>>(functor.release());
      problem.AddResidualBlock(cost.release(), nullptr, p);
    }
  if (problem.NumResidualBlocks() == 0) throw std::invalid_argument("no data points to fit");
  for (int k = 0; k < 2; ++k) {
    if (o.stable) {
      problem.SetParameterLowerBound(p, k, 0.0);
    } else {
      if (std::isfinite(o.lower[k])) problem.SetParameterLowerBound(p, k, o.lower[k]);
      if (std::isfinite(o.upper[k])) problem.SetParameterUpperBound(p, k, o.upper[k]);
    }
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = 1e-15;
  so.gradient_tolerance = 1e-15;
  so.parameter_tolerance = 1e-14;
  so.max_num_iterations = 200;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  CurveFitResult r;
  if (o.stable) {
    r.A1 = p[0] * r1[0] + p[1] * r2[0];
    r.A2 = p[0] * r1[1] + p[1] * r2[1];
  } else {
    r.A1 = p[0];
    r.A2 = p[1];
  }
  r.cost = summary.final_cost;
  r.iterations = static_cast<int>(summary.iterations.size());
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  r.message = summary.message;
  fill_statistics(curves, o.nu, r);
  return r;
}

}  // namespace

std::vector<double> predicted_stress(const CurveData& curve, double A1, double A2,
                                     std::optional<double> nu) {
  std::vector<double> p;
  p.reserve(curve.stretch.size());
  for (double l : curve.stretch) p.push_back(model_stress(curve.mode, A1, A2, l, nu));
  return p;
}

CurveFitResult fit_mooney_rivlin(const std::vector<CurveData>& curves, const CurveFitOptions& o) {
  if (curves.empty()) throw std::invalid_argument("no curves to fit");
  for (int k = 0; k < 2; ++k)
    if (o.lower[k] > o.upper[k])
      throw std::invalid_argument(std::string("bounds of A") + char('1' + k) + ": lower > upper");
  for (const auto& c : curves)
    if (c.stretch.size() != c.stress.size() || c.stretch.empty())
      throw std::invalid_argument(c.label +
                                  ": stretch and stress columns differ in length or are empty");
  if (o.method == CurveFitOptions::Method::lsdyna) {
    if (o.nu || o.stable || o.relative)
      throw std::invalid_argument(
          "--method lsdyna is LS-DYNA's plain linear fit: no --nu, --stable or --relative");
    return fit_lsdyna(curves);
  }
  if (o.stable && (std::isfinite(o.lower[0]) || std::isfinite(o.lower[1]) ||
                   std::isfinite(o.upper[0]) || std::isfinite(o.upper[1])))
    throw std::invalid_argument(
        "--stable confines A1, A2 to the Drucker cone; combine it with no explicit bounds");
  return fit_ceres(curves, o);
}

}  // namespace calib::fit
