// prepare_stages (calibrate.hpp): the fit definition's experiments read, converted to their
// specimens' abscissae, weighted and given simulators, stage by stage - every check that needs no
// simulation, so that bad input stops before the first run.
#include "calib/fit/calibrate.hpp"

#include "calib/io/csv.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace calib::fit {
namespace {

using nlohmann::json;

// The registry's own message for an unknown specimen (it lists the known ones).
std::string unknown_specimen_message(const SpecimenRegistry& reg, const std::string& specimen) {
  try {
    reg.at(specimen);
  } catch (const std::invalid_argument& err) {
    return std::string(err.what());
  }
  return std::string();
}

// Every CSV read once, by experiment name (all InputErrors surface here, before any simulation).
std::map<std::string, io::Curve> read_curves(const FitDefinition& def,
                                             const SpecimenRegistry& reg) {
  std::map<std::string, io::Curve> curves;
  for (const auto& e : def.experiments) {
    if (!reg.has(e.specimen))
      throw std::invalid_argument("experiment '" + e.name +
                                  "': " + unknown_specimen_message(reg, e.specimen));
    io::CurveSpec spec;
    spec.x = e.x_columns;
    spec.y = e.y_columns;
    curves.emplace(e.name, io::read_curve(e.csv, spec));
  }
  return curves;
}

// The measured points inside the experiment's range, abscissa converted to the specimen's
// quantity (strain <-> stretch); returns max |y| over them.
double take_points(PreparedExperiment& p, const ExperimentDef& e, const io::Curve& c,
                   const SpecimenKind& kind, const std::string& where) {
  auto convert = [&](double x) {
    if (c.x_quantity == kind.x_quantity) return x;
    if (c.x_quantity == "strain" && kind.x_quantity == "stretch") return 1.0 + x;
    if (c.x_quantity == "stretch" && kind.x_quantity == "strain") return x - 1.0;
    throw std::invalid_argument(where + ": abscissa '" + c.x_name + "' is " + c.x_quantity +
                                ", specimen " + e.specimen + " needs " + kind.x_quantity);
  };
  double ymax = 0.0;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    if (e.range && (c.x[i] < e.range->first || c.x[i] > e.range->second)) continue;
    p.x_file.push_back(c.x[i]);
    p.x.push_back(convert(c.x[i]));
    p.y.push_back(c.y[i]);
    ymax = std::max(ymax, std::abs(c.y[i]));
  }
  if (p.x.size() < 2) throw std::invalid_argument(where + ": fewer than 2 points inside range");
  return ymax;
}

// Per-point weights: residual_i = w_i (sim_i - y_i) with w_i = weight, weight / max |y|
// ("normalize") or weight / max(|y_i|, relative_floor max |y|) ("relative").
void set_weights(PreparedExperiment& p, const ExperimentDef& e, double ymax,
                 const std::string& where) {
  const bool relative = e.residual == ExperimentDef::Residual::relative;
  if ((e.normalize || relative) && !(ymax > 0))
    throw std::invalid_argument(where + (e.normalize ? ": normalize" : ": residual \"relative\"") +
                                " with an all-zero curve");
  p.w.assign(p.y.size(), e.weight / (e.normalize ? ymax : 1.0));
  if (relative) {
    for (std::size_t i = 0; i < p.y.size(); ++i)
      p.w[i] = e.weight / std::max(std::abs(p.y[i]), e.relative_floor * ymax);
    p.weighting = "relative";
  } else if (e.normalize) {
    p.weighting = "absolute / max abs(y)";
  }
}

PreparedExperiment prepare_experiment(const ExperimentDef& e, const StageDef& st,
                                      const io::Curve& c, const SpecimenKind& kind) {
  const std::string where = "experiment '" + e.name + "' (" + e.csv.string() + ")";
  PreparedExperiment p;
  p.name = e.name;
  p.csv = e.csv.string();
  p.specimen = e.specimen;
  p.x_name = c.x_name;
  p.y_name = c.y_name;
  p.x_quantity = kind.x_quantity;
  p.quasi_static = e.quasi_static;
  if (c.y_quantity != kind.y_quantity)
    throw std::invalid_argument(where + ": column '" + c.y_name + "' is " + c.y_quantity +
                                ", specimen " + e.specimen + " gives " + kind.y_quantity);
  const double ymax = take_points(p, e, c, kind, where);
  set_weights(p, e, ymax, where);
  // The stage's settings override the experiment's.
  json settings = e.settings;
  for (const auto& [k, v] : st.settings.items()) settings[k] = v;
  try {
    p.simulate = kind.make(settings);
  } catch (const std::invalid_argument& err) {
    throw std::invalid_argument(where + ", stage '" + st.name + "': " + err.what());
  }
  return p;
}

}  // namespace

std::vector<std::vector<PreparedExperiment>> prepare_stages(const FitDefinition& def,
                                                            const SpecimenRegistry& reg) {
  const std::map<std::string, io::Curve> curves = read_curves(def, reg);
  std::vector<std::vector<PreparedExperiment>> out;
  for (const auto& st : def.stages) {
    std::vector<PreparedExperiment> list;
    for (const auto& e : def.experiments) {
      if (!st.experiments.empty() &&
          std::find(st.experiments.begin(), st.experiments.end(), e.name) == st.experiments.end())
        continue;
      list.push_back(prepare_experiment(e, st, curves.at(e.name), reg.at(e.specimen)));
    }
    if (list.empty()) throw std::invalid_argument("stage '" + st.name + "': no experiments");
    out.push_back(std::move(list));
  }
  return out;
}

}  // namespace calib::fit
