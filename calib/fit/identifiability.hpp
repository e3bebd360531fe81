// Identifiability of a fit at its solution: which parameters (or combinations) the data fix,
// from the singular values of the Jacobian in log-scaled parameters, with covariance,
// correlation and 95 % Student t intervals where they are determined, and findings in words
// (a null direction named as the product it leaves free, a correlated pair with its remedy).
//
// Example:
//   Identifiability id = analyse_identifiability(J, {"cord_E", "cord_area"}, {250, 1.2}, cost);
//   if (!id.determined) for (auto& f : id.flags) std::cerr << f << "\n";
#pragma once

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace calib::fit {

struct Identifiability {
  std::vector<std::string> names;       // free parameters
  std::vector<double> singular_values;  // of J in log-scaled parameters (d r / d ln p), descending
  std::vector<double> relative_singular;             // / the largest
  std::vector<std::vector<double>> null_directions;  // right singular vectors of flagged values
  Eigen::MatrixXd covariance, correlation;           // physical units; NaN where not determined
  std::vector<double> std_error, ci_low, ci_high;    // 95 % (Student t), NaN where not determined
  double sigma2 = 0.0;                               // residual variance 2 cost / (m - n)
  std::vector<std::string> flags;  // human-readable findings (empty: all determined)
  bool determined = true;
};

// Identifiability from a Jacobian in physical units (rows residuals, columns `names`).
Identifiability analyse_identifiability(const Eigen::MatrixXd& J_physical,
                                        const std::vector<std::string>& names,
                                        const std::vector<double>& values, double cost);

}  // namespace calib::fit
