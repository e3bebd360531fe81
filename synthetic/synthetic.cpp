#include "synthetic/synthetic.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace calib::specimens {

std::vector<Test> synthetic_tests() {
  return {Test::tension_x, Test::tension_y, Test::compression_prism, Test::drop_hammer,
          Test::gas_gun};
}

std::string measured_column(Test t) { return is_impact(t) ? "load" : "stress"; }

std::vector<std::string> synthetic_columns(Test t) {
  return is_impact(t) ? std::vector<std::string>{"displacement", "load", "time"}
                      : std::vector<std::string>{"strain", "stress", "time"};
}

models::MaterialSet table1_material() {
  models::MaterialSet m;
  m.A1 = 0.5, m.A2 = 4.2, m.nu = 0.495;
  m.cord_E = 250.0, m.cord_area = 3.0;
  m.cord_angle_deg = std::atan(1.0 / 3.0) * 180.0 / std::numbers::pi;
  m.rho0 = 1.02e-3;
  return m;
}

models::MaterialSet table1_rate_material() {
  models::MaterialSet m = table1_material();
  m.form = models::RubberForm::split;
  m.prony_terms = 2;
  m.prony_g1 = 0.3, m.prony_tau1_ms = 0.3;
  m.prony_g2 = 0.2, m.prony_tau2_ms = 3000.0;
  return m;
}

std::vector<RateTest> rate_tests() {
  return {{Test::tension_x, kSlowTestSpeed, "tension_x", 2.5},
          {Test::tension_y, kSlowTestSpeed, "tension_y_slow", 20.0},
          {Test::tension_y, kFastTestSpeed, "tension_y_fast", 20.0},
          {Test::compression_prism, kSlowTestSpeed, "compression_prism_slow", 4.0},
          {Test::compression_prism, kFastTestSpeed, "compression_prism_fast", 4.0},
          {Test::drop_hammer, 0.0, "drop_hammer"},
          {Test::gas_gun, 0.0, "gas_gun"}};
}

void add_multiplicative_noise(Curve& c, const std::string& column, double sigma,
                              std::uint32_t seed) {
  std::vector<double>* y = nullptr;
  for (auto& col : c.columns)
    if (col.name == column) y = &col.values;
  if (!y) throw std::out_of_range("curve has no column '" + column + "'");
  std::mt19937 gen(seed);
  auto uniform = [&] { return (static_cast<double>(gen()) + 0.5) / 4294967296.0; };  // (0, 1)
  for (std::size_t i = 1; i < y->size(); ++i) {
    const double z =
        std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * std::numbers::pi * uniform());
    (*y)[i] *= 1.0 + sigma * z;
  }
}

}  // namespace calib::specimens
