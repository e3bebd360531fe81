// calib::fit::analyse_identifiability on Jacobians whose answer is known in closed form: two
// unit columns with inner product c give J^T J = [[1, c], [c, 1]], whose inverse is
// proportional to [[1, -c], [-c, 1]], so the parameter correlation is exactly -c.
#include "calib/fit/calibrate.hpp"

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
