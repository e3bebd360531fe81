#include "calib/fit/parameters.hpp"

#include "models/prony.hpp"
#include "models/rubber_law.hpp"

#include <cmath>
#include <stdexcept>

namespace calib::fit {

ParameterTable ParameterTable::defaults(models::RubberForm form, int prony_terms) {
  ParameterTable t;
  // The rubber law's own rows (models/rubber_law.hpp), its Prony terms (models/prony.hpp), then
  // the cords and the density.
  for (const auto& p : models::rubber_parameters(form))
    t.rows_.push_back({p.name, p.value, p.lower, p.upper, false, p.scale, p.unit});
  for (const auto& p : models::prony_parameters(prony_terms))
    t.rows_.push_back({p.name, p.value, p.lower, p.upper, false, p.scale, p.unit});
  // Bounds: physical admissibility, not prior knowledge.
  t.rows_.insert(t.rows_.end(), {
                                    {"cord_E", 250.0, 1.0, 1e5, false, 100.0, "MPa"},
                                    {"cord_area", 3.0, 1e-3, 100.0, false, 1.0, "mm^2"},
                                    {"cord_angle_deg", 18.43, 0.0, 90.0, false, 10.0, "deg"},
                                    {"density_factor", 1.0, 0.1, 10.0, false, 1.0, "-"},
                                });
  return t;
}

std::vector<std::string> ParameterTable::known_names() {
  std::vector<std::string> names;
  for (const auto& p : models::all_rubber_parameters()) names.push_back(p.name);
  for (const auto& p : models::kPronyParameters) names.push_back(p.name);
  names.insert(names.end(), {"cord_E", "cord_area", "cord_angle_deg", "density_factor"});
  return names;
}

std::vector<std::string> ParameterTable::names() const {
  std::vector<std::string> n;
  for (const auto& p : rows_) n.push_back(p.name);
  return n;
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
  for (const auto& p : models::all_rubber_parameters())
    if (name == p.name) {
      m.*p.field = v;
      return;
    }
  for (const auto& p : models::kPronyParameters)
    if (name == p.name) {
      m.*p.field = v;
      return;
    }
  if (name == "cord_E")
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
