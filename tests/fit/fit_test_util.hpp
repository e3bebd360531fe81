// Helpers for the fit tests: temporary folders, CSV writers, small definitions.
#pragma once

#include "calib/fit/calibrate.hpp"

#include "calib/fe/failure.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace fit_test {

inline std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("calib_fit_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline void write_csv(const std::filesystem::path& p, const std::vector<double>& x,
                      const std::vector<double>& y,
                      const std::string& header = "stretch,nominal_stress_MPa") {
  std::ofstream o(p);
  o.precision(17);
  o << header << "\n";
  for (std::size_t i = 0; i < x.size(); ++i) o << x[i] << "," << y[i] << "\n";
}

inline std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(a + (b - a) * i / (n - 1));
  return v;
}

inline double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// A nonlinear test specimen y = A1 (exp(A2 (x - 1)) - 1) that fails (as an FE run would, with
// fe::SimulationFailure) wherever A2 > fail_above; `calls` counts every simulation.
inline calib::fit::SpecimenKind exp_kind(double fail_above,
                                         std::shared_ptr<std::atomic<long>> calls) {
  calib::fit::SpecimenKind k{"exp_test", "test: A1 (exp(A2 (x-1)) - 1)", "stretch", "stress", {}};
  k.make = [fail_above, calls](const nlohmann::json&) -> calib::fit::Simulator {
    return [fail_above, calls](const calib::models::MaterialSet& m, const std::vector<double>& x) {
      ++*calls;
      if (m.A2 > fail_above)
        throw calib::fe::SimulationFailure(calib::fe::SimulationFailure::Kind::negative_jacobian,
                                           "test", 0, 0.0,
                                           "injected failure: A2 in the failing region");
      calib::fit::SimOutput o;
      for (double v : x) o.y.push_back(m.A1 * (std::exp(m.A2 * (v - 1.0)) - 1.0));
      return o;
    };
  };
  return k;
}

}  // namespace fit_test
