#include "calib/fit/parameters.hpp"

#include <cmath>
#include <stdexcept>

namespace calib::fit {

ParameterTable ParameterTable::defaults() {
  ParameterTable t;
  // Bounds: physical admissibility, not prior knowledge. nu < 0.5 (MAT_027's D blows up at 0.5),
  // and above ~0.45 because a lower PR makes D < 0 (models/homogeneous.hpp MAT_027 note).
  t.rows_ = {
      {"A1", 0.5, -5.0, 20.0, false, 1.0, "MPa"},
      {"A2", 4.2, -5.0, 20.0, false, 1.0, "MPa"},
      {"nu", 0.495, 0.46, 0.4999, false, 0.01, "-"},
      {"cord_E", 250.0, 1.0, 1e5, false, 100.0, "MPa"},
      {"cord_area", 3.0, 1e-3, 100.0, false, 1.0, "mm^2"},
      {"cord_angle_deg", 18.43, 0.0, 90.0, false, 10.0, "deg"},
      {"density_factor", 1.0, 0.1, 10.0, false, 1.0, "-"},
  };
  return t;
}

const std::vector<std::string>& ParameterTable::known_names() {
  static const std::vector<std::string> names{
      "A1", "A2", "nu", "cord_E", "cord_area", "cord_angle_deg", "density_factor"};
  return names;
}

Parameter& ParameterTable::at(const std::string& name) {
  for (auto& p : rows_)
    if (p.name == name) return p;
  throw std::invalid_argument("unknown parameter '" + name + "'");
}
const Parameter& ParameterTable::at(const std::string& name) const {
  return const_cast<ParameterTable*>(this)->at(name);
}
bool ParameterTable::has(const std::string& name) const {
  for (const auto& p : rows_)
    if (p.name == name) return true;
  return false;
}

std::vector<int> ParameterTable::free_indices() const {
  std::vector<int> idx;
  for (std::size_t i = 0; i < rows_.size(); ++i)
    if (rows_[i].free) idx.push_back(static_cast<int>(i));
  return idx;
}
std::vector<std::string> ParameterTable::free_names() const {
  std::vector<std::string> n;
  for (const auto& p : rows_)
    if (p.free) n.push_back(p.name);
  return n;
}
std::vector<double> ParameterTable::free_scaled() const {
  std::vector<double> z;
  for (const auto& p : rows_)
    if (p.free) z.push_back(p.value / p.scale);
  return z;
}
void ParameterTable::set_free_scaled(const std::vector<double>& z) {
  std::size_t k = 0;
  for (auto& p : rows_)
    if (p.free) {
      if (k >= z.size()) throw std::logic_error("set_free_scaled: size mismatch");
      p.value = z[k++] * p.scale;
    }
  if (k != z.size()) throw std::logic_error("set_free_scaled: size mismatch");
}
std::vector<double> ParameterTable::values() const {
  std::vector<double> v;
  for (const auto& p : rows_) v.push_back(p.value);
  return v;
}
void ParameterTable::set_values(const std::vector<double>& v) {
  if (v.size() != rows_.size()) throw std::logic_error("set_values: size mismatch");
  for (std::size_t i = 0; i < v.size(); ++i) rows_[i].value = v[i];
}

void set_material_value(models::MaterialSet& m, const std::string& name, double v) {
  if (name == "A1")
    m.A1 = v;
  else if (name == "A2")
    m.A2 = v;
  else if (name == "nu")
    m.nu = v;
  else if (name == "cord_E")
    m.cord_E = v;
  else if (name == "cord_area")
    m.cord_area = v;
  else if (name == "cord_angle_deg")
    m.cord_angle_deg = v;
  else if (name == "density_factor")
    m.rho0 *= v;
  else
    throw std::invalid_argument("unknown parameter '" + name + "'");
}

models::MaterialSet ParameterTable::apply(models::MaterialSet base) const {
  for (const auto& p : rows_) set_material_value(base, p.name, p.value);
  return base;
}

void ParameterTable::validate() const {
  for (const auto& p : rows_) {
    const std::string where = "parameter '" + p.name + "': ";
    if (!std::isfinite(p.value)) throw std::invalid_argument(where + "value is not finite");
    if (std::isnan(p.lower) || std::isnan(p.upper))
      throw std::invalid_argument(where + "bound is NaN");
    if (p.lower > p.upper)
      throw std::invalid_argument(where + "lower bound " + std::to_string(p.lower) +
                                  " > upper bound " + std::to_string(p.upper));
    if (p.value < p.lower || p.value > p.upper)
      throw std::invalid_argument(where + "initial value " + std::to_string(p.value) +
                                  " outside its bounds [" + std::to_string(p.lower) + ", " +
                                  std::to_string(p.upper) + "]");
    if (!(p.scale > 0.0) || !std::isfinite(p.scale))
      throw std::invalid_argument(where + "scale must be finite and > 0");
  }
}

}  // namespace calib::fit
