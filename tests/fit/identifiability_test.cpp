// calib::fit::analyse_identifiability on Jacobians whose answer is known in closed form: two
// unit columns with inner product c give J^T J = [[1, c], [c, 1]], whose inverse is
// proportional to [[1, -c], [-c, 1]], so the parameter correlation is exactly -c.
#include "calib/fit/calibrate.hpp"
#include "calib/fit/student_t.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

namespace {

// m x 2 Jacobian with unit columns at inner product c (values 1: no log scaling).
Eigen::MatrixXd pair_with_inner_product(double c, int m = 40) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, 2);
  for (int i = 0; i < m; ++i) J(i, 0) = std::sin(0.37 * i + 0.2);
  J.col(0).normalize();
  Eigen::VectorXd v(m);
  for (int i = 0; i < m; ++i) v(i) = std::cos(1.13 * i);
  v -= v.dot(J.col(0)) * J.col(0);
  v.normalize();
  J.col(1) = c * J.col(0) + std::sqrt(1 - c * c) * v;
  return J;
}

std::string all_flags(const calib::fit::Identifiability& id) {
  std::string s;
  for (const auto& f : id.flags) s += f + "\n";
  return s;
}

}  // namespace

TEST_CASE(
    "identifiability: |rho| > 0.95 flags the pair, and cord area vs angle names the 45-degree "
    "tension test",
    "[fit]") {
  const auto id = calib::fit::analyse_identifiability(
      pair_with_inner_product(0.968), {"cord_area", "cord_angle_deg"}, {1.0, 1.0}, 0.01);
  CHECK(id.correlation(0, 1) == Approx(-0.968).epsilon(1e-9));
  CHECK_FALSE(id.determined);
  const std::string f = all_flags(id);
  INFO(f);
  CHECK(f.find("> 0.95: the data separate them only weakly") != std::string::npos);
  CHECK(f.find("specimen_angle_deg") != std::string::npos);
  CHECK(f.find("45 degrees") != std::string::npos);
  // No singular value is small enough for the SVD rule: this is the correlation rule alone.
  CHECK(id.relative_singular[1] > 1e-3);
}

TEST_CASE("identifiability: a pair at |rho| = 0.9 is determined, at 0.995 it is 'hardly separated'",
          "[fit]") {
  const auto ok = calib::fit::analyse_identifiability(pair_with_inner_product(0.9), {"A1", "A2"},
                                                      {1.0, 1.0}, 0.01);
  CHECK(ok.correlation(0, 1) == Approx(-0.9).epsilon(1e-9));
  CHECK(ok.determined);
  CHECK(ok.flags.empty());
  const auto bad = calib::fit::analyse_identifiability(pair_with_inner_product(0.995), {"A1", "A2"},
                                                       {1.0, 1.0}, 0.01);
  CHECK_FALSE(bad.determined);
  CHECK(all_flags(bad).find("> 0.99: the data hardly separate them") != std::string::npos);
  CHECK(all_flags(bad).find("45 degrees") ==
        std::string::npos);  // the remedy is specific to the cords
}

// Condition number: J^T J of the pair has eigenvalues 1 +- c, so the singular values of J are
// sqrt(1 +- c) and the condition number sqrt((1 + c) / (1 - c)) exactly.
TEST_CASE("identifiability: the condition number is sqrt((1 + c) / (1 - c)) for the pair",
          "[fit]") {
  const double c = 0.9;
  const auto id = calib::fit::analyse_identifiability(pair_with_inner_product(c), {"A1", "A2"},
                                                      {1.0, 1.0}, 0.01);
  CHECK(id.condition == Approx(std::sqrt((1 + c) / (1 - c))).epsilon(1e-9));
}

// experiment_views on a Jacobian built so that every answer is a closed form: a quasi-static
// block that sees only p0 (column u), two impact blocks that see only p1 (columns v, w), all
// unit vectors on disjoint rows. J^T J = diag(1, 2), so the 95 % half-width of p_j is
// 100 t sqrt(sigma2 / d_j) %; leaving out one impact gives diag(1, 1); leaving out both (or the
// quasi-static block) leaves a zero column: not determined. Sight: a unit column over n rows has
// rms 1 / sqrt(n).
TEST_CASE("identifiability: experiment views leave blocks out as the closed forms say", "[fit]") {
  using calib::fit::ExperimentRows;
  const int n = 30;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * n, 2);
  for (int i = 0; i < n; ++i) {
    J(i, 0) = std::sin(0.3 * i + 0.1);
    J(n + i, 1) = std::cos(0.7 * i);
    J(2 * n + i, 1) = std::sin(1.1 * i + 0.4);
  }
  for (int b = 0; b < 3; ++b) J.block(b * n, b == 0 ? 0 : 1, n, 1).normalize();
  const std::vector<ExperimentRows> rows{
      {"tension", 0, n, false}, {"hammer", n, n, true}, {"gun", 2 * n, n, true}};
  const double sigma2 = 4e-4;
  const int dof = 3 * n - 2;
  const auto v = calib::fit::experiment_views(J, rows, {1.0, 1.0}, sigma2, dof);
  const double t = calib::fit::student_t975(dof);
  REQUIRE(v.sight.size() == 3);
  CHECK(v.sight[0][0] == Approx(1 / std::sqrt(double(n))).epsilon(1e-12));
  CHECK(v.sight[0][1] == 0.0);
  CHECK(v.sight[1][0] == 0.0);
  CHECK(v.sight[2][1] == Approx(1 / std::sqrt(double(n))).epsilon(1e-12));
  // all, without tension, without hammer, without gun, without the impacts
  REQUIRE(v.without.size() == 5);
  CHECK(v.without[0].label == "all");
  CHECK(v.without[0].halfwidth_pct[0] == Approx(100 * t * std::sqrt(sigma2)).epsilon(1e-9));
  CHECK(v.without[0].halfwidth_pct[1] == Approx(100 * t * std::sqrt(sigma2 / 2)).epsilon(1e-9));
  CHECK(v.without[0].condition == Approx(std::sqrt(2.0)).epsilon(1e-9));
  CHECK(v.without[1].label == "without tension");
  CHECK(std::isnan(v.without[1].halfwidth_pct[0]));
  CHECK(v.without[2].label == "without hammer");
  CHECK(v.without[2].halfwidth_pct[1] == Approx(100 * t * std::sqrt(sigma2)).epsilon(1e-9));
  CHECK(v.without[2].condition == Approx(1.0).epsilon(1e-9));
  CHECK(v.without[4].label == "without the impacts");
  CHECK(std::isnan(v.without[4].halfwidth_pct[1]));
  CHECK(v.without[4].halfwidth_pct[0] == Approx(100 * t * std::sqrt(sigma2)).epsilon(1e-9));
}
