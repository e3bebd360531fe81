// The one parameter table of a calibration (FEBio's named parameter lists, ceres'
// SetParameterLower/UpperBound; docs/design.md): the optimiser, the global search,
// the identifiability analysis, the report and the card writer all read the same rows.
//
// Names and what they set in models::MaterialSet:
//   the rubber law's own  (models/rubber_law.hpp: each law's kParameters), e.g.
//     A1, A2 (MPa)        Mooney-Rivlin constants (= LS-DYNA A, B = C10, C01), mat027 and split
//     C10, C20, C30 (MPa) Yeoh constants (C10 sets MaterialSet::A1)
//     nu (-)              small-strain Poisson ratio of the rubber
//   prony_g<i>, prony_tau<i>_ms  the first `prony_terms` Prony terms (models/prony.hpp):
//                         relative modulus (-) and relaxation time (ms), i = 1..4
//   cord_E (MPa)          cord Young modulus
//   cord_area (mm^2)      cord cross-section
//   cord_angle_deg (deg)  cord angle to x (embedded cords; shared-node cords take it from the mesh)
//   density_factor (-)    multiplies rho0 (impact tests only see it; quasi-static tests must not)
//
// The optimiser works on z = value / scale ("scale" = a typical magnitude), so that a unit step
// means the same in every coordinate and the trust region and finite-difference steps are sane.
#pragma once

#include "models/material_set.hpp"

#include <string>
#include <vector>

namespace calib::fit {

struct Parameter {
  std::string name;
  double value = 0.0;
  double lower = -1e300;
  double upper = 1e300;
  bool free = false;
  double scale = 1.0;
  std::string unit;
};

class ParameterTable {
 public:
  // [KM07] Table 1 values with physical bounds; all fixed. The rubber rows are those of the
  // form's law (default MAT_027: A1, A2, nu), then its first `prony_terms` Prony terms.
  static ParameterTable defaults(models::RubberForm form = {}, int prony_terms = 0);
  static std::vector<std::string> known_names();  // every law's rubber names, then the rest
  std::vector<std::string> names() const;         // this table's rows in order

  std::vector<Parameter>& rows() { return rows_; }
  const std::vector<Parameter>& rows() const { return rows_; }
  Parameter& at(const std::string& name);  // throws std::invalid_argument
  const Parameter& at(const std::string& name) const;
  bool has(const std::string& name) const;

  std::vector<int> free_indices() const;
  std::vector<std::string> free_names() const;
  std::vector<double> free_scaled() const;             // z = value / scale of the free rows
  void set_free_scaled(const std::vector<double>& z);  // inverse
  std::vector<double> values() const;                  // all rows in order
  void set_values(const std::vector<double>& v);

  // Material with this table's values written over `base`.
  models::MaterialSet apply(models::MaterialSet base) const;
  // lower <= value <= upper, finite, scale > 0; throws std::invalid_argument naming the row.
  void validate() const;

 private:
  std::vector<Parameter> rows_;
};

// Writes one named value into a material set (throws std::invalid_argument for an unknown name).
void set_material_value(models::MaterialSet& m, const std::string& name, double value);

}  // namespace calib::fit
