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
  double condition = 0.0;  // largest / smallest singular value (inf: a direction not determined)
};

// What each experiment of a stage contributes to its identifiability, from the same Jacobian
// (no extra simulation):
//   sight[e][j]   rms over experiment e's rows of d r / d ln p_j: with relative residuals the
//                 curve's rms change in % per 1 % change of p_j, i.e. which parameters (which
//                 taus) a test can see at all;
//   without[k]    the 95 % half-widths (% of the value; NaN: not determined) and the condition
//                 number with a block of rows left out: each experiment alone and, when the
//                 stage mixes impacts and quasi-static tests, all the impacts together.
struct ExperimentRows {
  std::string name;
  long first = 0, count = 0;  // rows of the stacked Jacobian
  bool impact = false;
};
struct LeftOut {
  std::string label;                  // "all", "without drop_hammer", "without the impacts"
  std::vector<double> halfwidth_pct;  // per free parameter, NaN where not determined
  double condition = 0.0;
};
struct ExperimentViews {
  std::vector<std::string> experiments;
  std::vector<std::vector<double>> sight;  // [experiment][parameter]
  std::vector<LeftOut> without;
};
ExperimentViews experiment_views(const Eigen::MatrixXd& J_physical,
                                 const std::vector<ExperimentRows>& rows,
                                 const std::vector<double>& values, double sigma2, int dof);

// Identifiability from a Jacobian in physical units (rows residuals, columns `names`).
Identifiability analyse_identifiability(const Eigen::MatrixXd& J_physical,
                                        const std::vector<std::string>& names,
                                        const std::vector<double>& values, double cost);

}  // namespace calib::fit
