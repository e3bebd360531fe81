// The virtual laboratory of [KM07] §3-5 (see specimen.hpp for the choices and their sources):
// the tests' names, their set-ups and the measured curve. The model is specimen_build.cpp's, the
// explicit run specimen_simulate.cpp's, the static path static_simulate.cpp's.
#include "specimens/specimen.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace calib::specimens {

const char* to_string(Test t) {
  switch (t) {
    case Test::tension_x: return "tension_x";
    case Test::tension_y: return "tension_y";
    case Test::compression_prism: return "compression_prism";
    case Test::compression_cylinder: return "compression_cylinder";
    case Test::drop_hammer: return "drop_hammer";
    case Test::gas_gun: return "gas_gun";
  }
  return "?";
}

const char* to_string(CordPlacement c) {
  switch (c) {
    case CordPlacement::none: return "none";
    case CordPlacement::shared_node: return "shared_node";
    case CordPlacement::embedded: return "embedded";
  }
  return "?";
}

Test test_from_string(const std::string& s0) {
  std::string s = s0;
  std::replace(s.begin(), s.end(), '-', '_');
  for (Test t : {Test::tension_x, Test::tension_y, Test::compression_prism,
                 Test::compression_cylinder, Test::drop_hammer, Test::gas_gun})
    if (s == to_string(t)) return t;
  throw std::invalid_argument(
      "unknown test '" + s0 +
      "' (tension_x, tension_y, compression_prism, compression_cylinder, drop_hammer, gas_gun)");
}

CordPlacement placement_from_string(const std::string& s0) {
  std::string s = s0;
  std::replace(s.begin(), s.end(), '-', '_');
  for (CordPlacement c : {CordPlacement::none, CordPlacement::shared_node, CordPlacement::embedded})
    if (s == to_string(c)) return c;
  throw std::invalid_argument("unknown cord placement '" + s0 + "' (none, shared_node, embedded)");
}

// ---------------------------------------------------------------------------------------------
// Set-ups.

Setup Setup::paper(Test t) {
  Setup s;
  s.test = t;
  const double side = 12.5 * std::sqrt(std::numbers::pi);  // c = R sqrt(pi), §3
  switch (t) {
    case Test::tension_x: break;  // the defaults of the struct
    case Test::tension_y:
      s.lx = 20.0, s.ly = 75.0, s.nx = 9, s.ny = 33;
      s.max_strain = 1.10;  // §4: the y test ends at 110 %
      break;
    case Test::compression_prism:
    case Test::drop_hammer:
    case Test::gas_gun:
      s.lx = s.ly = side, s.lz = 18.0, s.nx = s.ny = 9, s.nz = 11;
      // 5 layers at stride 3 give r = 0.357, i.e. the paper's 0.737 rho0 of §5.
      s.cord_layers = 5;
      // Traction-free cord ends (Setup::cord_cut_length): one shared-node segment of this mesh.
      s.cord_cut_length = std::hypot(s.cord_k * s.lx / s.nx, s.ly / s.ny);
      s.max_strain = 0.75;
      if (t == Test::drop_hammer) s.speed = 7.0, s.impactor_mass = 12.0e3;
      if (t == Test::gas_gun) s.speed = 50.0, s.impactor_mass = 385.0;
      break;
    case Test::compression_cylinder:
      s.lx = s.ly = 25.0, s.lz = 18.0, s.nx = 8, s.ny = 3, s.nz = 11;
      s.cords = CordPlacement::none;  // Fig. 8 compares rubber-only models
      s.cord_layers = 0;
      s.max_strain = 0.75;
      break;
  }
  return s;
}

Setup Setup::fast(Test t) {
  Setup s = paper(t);
  if (is_impact(t)) return s;
  // Loading times of ~10-20 bar-wave transits (see the quasi-static test): KE/IE stays below
  // 1 % and the curve within 2 % of the 0.5 m/s one.
  if (t == Test::tension_x) s.speed = 5.0;
  if (t == Test::tension_y) s.speed = 10.0;
  if (t == Test::compression_prism || t == Test::compression_cylinder) s.speed = 2.0;
  s.ramp_time = 0.0;  // computed: several transits
  return s;
}

Setup Setup::refined(int factor) const {
  if (factor < 1) throw std::invalid_argument("refined: factor must be >= 1");
  Setup s = *this;
  s.nx *= factor, s.ny *= factor, s.nz *= factor;
  if (s.test != Test::compression_cylinder) s.cord_stride *= factor;  // the same cords
  return s;
}

// ---------------------------------------------------------------------------------------------
// Curve.

const Column& Curve::column(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return c;
  throw std::out_of_range("curve has no column '" + name + "'");
}

double Curve::interpolate(const std::string& xname, const std::string& yname, double at) const {
  const auto& x = column(xname).values;
  const auto& y = column(yname).values;
  if (x.empty()) throw std::out_of_range("empty curve");
  if (at <= x.front()) return y.front();
  for (std::size_t i = 1; i < x.size(); ++i)
    if (at <= x[i]) {
      const double t = x[i] > x[i - 1] ? (at - x[i - 1]) / (x[i] - x[i - 1]) : 1.0;
      return y[i - 1] + t * (y[i] - y[i - 1]);
    }
  return y.back();
}

}  // namespace calib::specimens
