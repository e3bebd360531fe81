#include "calib/fit/definition.hpp"

#include "models/prony.hpp"

#include "calib/fit/registry.hpp"
#include "calib/io/error.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"

#include <nlopt.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace calib::fit {
namespace {

using nlohmann::json;

template <class T> T get(const json& j, const char* key, const std::string& where) {
  try {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>)
      return integer_value<T>(j.at(key), where + ": '" + key + "'");
    else
      return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw std::invalid_argument(where + ": '" + key + "' missing or of the wrong type");
  }
}
template <class T> T get_or(const json& j, const char* key, T def, const std::string& where) {
  return j.contains(key) ? get<T>(j, key, where) : def;
}

double number(const json& j, const char* key, double def, const std::string& where) {
  if (!j.contains(key)) return def;
  const json& v = j[key];
  if (v.is_number()) return v.get<double>();
  // JSON has no infinity: allow the strings "inf"/"-inf" for open bounds.
  if (v.is_string() && (v == "inf" || v == "+inf")) return 1e300;
  if (v.is_string() && v == "-inf") return -1e300;
  throw std::invalid_argument(where + ": '" + key + "' must be a number");
}

std::vector<std::string> string_list(const json& j, const char* key, const std::string& where) {
  const json& v = j.at(key);
  if (v.is_string()) return {v.get<std::string>()};
  if (!v.is_array())
    throw std::invalid_argument(where + ": '" + key + "' must be a string or an array of strings");
  std::vector<std::string> out;
  for (const auto& e : v) {
    if (!e.is_string()) throw std::invalid_argument(where + ": '" + key + "' must contain strings");
    out.push_back(e.get<std::string>());
  }
  return out;
}

// Whether `name` is one of NLopt's algorithm names. Not nlopt_algorithm_from_string: for an
// unknown name it returns (nlopt_algorithm)-1, outside the enum's range, and merely loading that
// value is undefined behaviour (UBSan "not a valid value for type 'const nlopt_algorithm'",
// found by tests/fuzz/fuzz_fit_definition on "method": "mulrtitast"); an optimiser may also
// drop the "< 0" test that was meant to catch it.
bool is_nlopt_algorithm(const std::string& name) {
  for (int i = 0; i < NLOPT_NUM_ALGORITHMS; ++i)
    if (const char* s = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(i)); s && name == s)
      return true;
  return false;
}

void parse_global(const json& g, GlobalOptions& o, const std::string& where) {
  check_keys(g, {"method", "starts", "seed", "max_evaluations"}, where);
  o.method = get_or<std::string>(g, "method", o.method, where);
  o.starts = get_or<int>(g, "starts", o.starts, where);
  o.seed = get_or<unsigned>(g, "seed", o.seed, where);
  o.max_evaluations = get_or<int>(g, "max_evaluations", o.max_evaluations, where);
  if (o.method != "none" && o.method != "multistart") {
    if (!is_nlopt_algorithm(o.method))
      throw std::invalid_argument(where + ": method '" + o.method +
                                  "' is neither none, multistart nor an NLopt algorithm name");
    // Only derivative-free algorithms: each gradient would cost a finite-difference Jacobian.
    if (o.method.size() < 3 || o.method[1] != 'N' || o.method[2] != '_')
      throw std::invalid_argument(where + ": NLopt algorithm '" + o.method +
                                  "' needs gradients; use a derivative-free one (GN_*, LN_*)");
  }
  if (o.starts < 1 || o.max_evaluations < 1)
    throw std::invalid_argument(where + ": starts and max_evaluations must be >= 1");
}

void parse_optimizer(const json& j, OptimizerOptions& o, const std::string& where) {
  check_keys(j,
             {"max_iterations", "function_tolerance", "gradient_tolerance", "parameter_tolerance",
              "fd_step", "fd_scheme", "threads", "initial_trust_region_radius", "relative_offset",
              "global"},
             where);
  o.max_iterations = get_or<int>(j, "max_iterations", o.max_iterations, where);
  o.function_tolerance = number(j, "function_tolerance", o.function_tolerance, where);
  o.gradient_tolerance = number(j, "gradient_tolerance", o.gradient_tolerance, where);
  o.parameter_tolerance = number(j, "parameter_tolerance", o.parameter_tolerance, where);
  o.fd_step = number(j, "fd_step", o.fd_step, where);
  if (j.contains("fd_scheme")) {
    const std::string fs = get_or<std::string>(j, "fd_scheme", "central", where);
    if (fs != "central" && fs != "forward")
      throw std::invalid_argument(where + ".fd_scheme: must be central or forward, not '" + fs +
                                  "'");
    o.fd_central = fs == "central";
  }
  o.threads = get_or<int>(j, "threads", o.threads, where);
  o.initial_trust_region_radius =
      number(j, "initial_trust_region_radius", o.initial_trust_region_radius, where);
  o.relative_offset = number(j, "relative_offset", o.relative_offset, where);
  if (!(o.relative_offset >= 0.0))
    throw std::invalid_argument(where + ".relative_offset: must be >= 0 (0 switches the test off)");
  if (j.contains("global")) parse_global(j["global"], o.global, where + ".global");
  if (o.max_iterations < 0 || !(o.fd_step > 0.0 && o.fd_step < 0.1) ||
      !(o.initial_trust_region_radius > 0.0))
    throw std::invalid_argument(
        where + ": need max_iterations >= 0, 0 < fd_step < 0.1, initial_trust_region_radius > 0");
}

void parse_material(const json& m, models::MaterialSet& material, const std::string& W) {
  check_keys(m, {"form", "rho0", "cord_layers", "cord_nu", "prony_terms"}, W);
  const std::string form = get_or<std::string>(m, "form", "mat027", W);
  const auto parsed = models::parse_rubber_form(form);
  if (!parsed) throw std::invalid_argument(W + ": form must be " + models::rubber_form_names());
  material.form = *parsed;
  material.rho0 = number(m, "rho0", material.rho0, W);
  material.cord_layers = get_or<int>(m, "cord_layers", material.cord_layers, W);
  material.cord_nu = number(m, "cord_nu", material.cord_nu, W);
  // Prony terms (models/prony.hpp): their rows join the parameter table; split laws only.
  material.prony_terms = get_or<int>(m, "prony_terms", 0, W);
  if (material.prony_terms < 0 || material.prony_terms > models::kMaxPronyTerms)
    throw std::invalid_argument(W + ".prony_terms: must be 0.." +
                                std::to_string(models::kMaxPronyTerms));
  if (material.prony_terms > 0 && material.form == models::RubberForm::mat027)
    throw std::invalid_argument(W + ".prony_terms: " + *models::prony_error(material));
}

void parse_parameters(const json& ps, ParameterTable& table, const std::string& W) {
  if (!ps.is_object()) throw std::invalid_argument(W + ": must be an object");
  for (const auto& [name, row] : ps.items()) {
    const std::string w = W + "." + name;
    if (!table.has(name)) {
      std::string known;
      for (const auto& n : table.names()) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument(w + ": unknown parameter (known: " + known + ")");
    }
    check_keys(row, {"value", "lower", "upper", "free", "scale", "unit"}, w);
    Parameter& p = table.at(name);
    p.value = number(row, "value", p.value, w);
    p.lower = number(row, "lower", p.lower, w);
    p.upper = number(row, "upper", p.upper, w);
    p.free = get_or<bool>(row, "free", p.free, w);
    p.scale = number(row, "scale", p.scale, w);
    if (row.contains("unit") && get<std::string>(row, "unit", w) != p.unit)
      throw std::invalid_argument(w + ": unit must be " + p.unit +
                                  " (calib's internal units, models/units.hpp)");
  }
}

// The "quasi_static" key of object o (the definition or an experiment), `def` if absent.
ExperimentDef::QuasiStatic guard_policy(const json& o, ExperimentDef::QuasiStatic def,
                                        const std::string& w) {
  if (!o.contains("quasi_static")) return def;
  const std::string v = get_or<std::string>(o, "quasi_static", "", w);
  if (v == "stop") return ExperimentDef::QuasiStatic::stop;
  if (v == "valid_range") return ExperimentDef::QuasiStatic::valid_range;
  throw std::invalid_argument(w + ": quasi_static must be \"stop\" or \"valid_range\", not \"" + v +
                              "\"");
}

// The residual's form: weight, normalize, residual, relative_floor.
void parse_residual(const json& e, ExperimentDef& x, const std::string& w) {
  x.weight = number(e, "weight", 1.0, w);
  if (!(x.weight > 0.0) || !std::isfinite(x.weight))
    throw std::invalid_argument(w + ": weight must be > 0");
  x.normalize = get_or<bool>(e, "normalize", false, w);
  const std::string residual = get_or<std::string>(e, "residual", "absolute", w);
  if (residual == "relative")
    x.residual = ExperimentDef::Residual::relative;
  else if (residual != "absolute")
    throw std::invalid_argument(w + ": residual must be \"absolute\" or \"relative\", not \"" +
                                residual + "\"");
  if (e.contains("relative_floor")) {
    if (x.residual != ExperimentDef::Residual::relative)
      throw std::invalid_argument(w + ": relative_floor needs residual \"relative\"");
    x.relative_floor = number(e, "relative_floor", x.relative_floor, w);
    if (!(x.relative_floor > 0.0 && x.relative_floor < 1.0))
      throw std::invalid_argument(w + ": relative_floor must be in (0, 1)");
  }
  if (x.normalize && x.residual == ExperimentDef::Residual::relative)
    throw std::invalid_argument(w +
                                ": normalize and residual \"relative\" exclude each other "
                                "(relative residuals are already dimensionless)");
}

// Experiment e (index in d.experiments so far); its name must be new to `names`.
ExperimentDef parse_experiment(const json& e, const FitDefinition& d,
                               ExperimentDef::QuasiStatic guard_default,
                               std::set<std::string>& names, const std::string& W) {
  std::string w = W + ".experiments[" + std::to_string(d.experiments.size()) + "]";
  check_keys(e,
             {"name", "csv", "x", "y", "specimen", "settings", "range", "weight", "normalize",
              "residual", "relative_floor", "quasi_static"},
             w);
  ExperimentDef x;
  x.name = get<std::string>(e, "name", w);
  w += " (" + x.name + ")";
  if (!names.insert(x.name).second) throw std::invalid_argument(w + ": duplicate experiment name");
  x.csv = d.base_dir / get<std::string>(e, "csv", w);
  if (e.contains("x")) x.x_columns = string_list(e, "x", w);
  if (e.contains("y")) x.y_columns = string_list(e, "y", w);
  x.specimen = get<std::string>(e, "specimen", w);
  if (e.contains("settings")) {
    x.settings = e["settings"];
    if (!x.settings.is_object()) throw std::invalid_argument(w + ": settings must be an object");
  }
  if (e.contains("range")) {
    const json& r = e["range"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() ||
        !(r[0].get<double>() < r[1].get<double>()))
      throw std::invalid_argument(w + ": range must be [lo, hi] with lo < hi");
    x.range = std::pair{r[0].get<double>(), r[1].get<double>()};
  }
  parse_residual(e, x, w);
  x.quasi_static = guard_policy(e, guard_default, w);
  return x;
}

// A stage's "set": parameter values inside their bounds.
void parse_stage_set(const json& set, const ParameterTable& table, StageDef& st,
                     const std::string& w) {
  if (!set.is_object()) throw std::invalid_argument(w + ": set must be an object");
  for (const auto& [n, v] : set.items()) {
    if (!table.has(n)) throw std::invalid_argument(w + ": unknown parameter '" + n + "' in set");
    if (!v.is_number()) throw std::invalid_argument(w + ": set." + n + " must be a number");
    const Parameter& p = table.at(n);
    const double val = v.get<double>();
    if (val < p.lower || val > p.upper)
      throw std::invalid_argument(w + ": set." + n + " = " + std::to_string(val) +
                                  " outside its bounds");
    st.set[n] = val;
  }
}

// Stage s (index in d.stages so far) over the experiments in `names`.
StageDef parse_stage(const json& s, const FitDefinition& d, const std::set<std::string>& names,
                     const std::string& W) {
  std::string w = W + ".stages[" + std::to_string(d.stages.size()) + "]";
  check_keys(s, {"name", "experiments", "free", "set", "settings", "optimizer"}, w);
  StageDef st;
  st.name = get_or<std::string>(s, "name", "stage" + std::to_string(d.stages.size() + 1), w);
  w += " (" + st.name + ")";
  if (s.contains("experiments")) st.experiments = string_list(s, "experiments", w);
  for (const auto& n : st.experiments)
    if (!names.count(n)) throw std::invalid_argument(w + ": unknown experiment '" + n + "'");
  if (s.contains("free")) {
    st.free = string_list(s, "free", w);
    for (const auto& n : *st.free)
      if (!d.parameters.has(n))
        throw std::invalid_argument(w + ": unknown parameter '" + n + "' in free");
  }
  if (s.contains("set")) parse_stage_set(s["set"], d.parameters, st, w);
  if (s.contains("settings")) {
    st.settings = s["settings"];
    if (!st.settings.is_object()) throw std::invalid_argument(w + ": settings must be an object");
  }
  st.optimizer = d.optimizer;
  if (s.contains("optimizer")) parse_optimizer(s["optimizer"], st.optimizer, w + ".optimizer");
  return st;
}

}  // namespace

FitDefinition parse_definition(const json& j, const std::filesystem::path& base_dir) {
  const std::string W = "fit definition";
  check_keys(j,
             {"name", "description", "output_dir", "material", "parameters", "experiments",
              "stages", "optimizer", "drucker", "quasi_static"},
             W);
  FitDefinition d;
  d.source = j;
  d.base_dir = base_dir;
  d.name = get<std::string>(j, "name", W);
  if (d.name.empty() || d.name.find('/') != std::string::npos)
    throw std::invalid_argument(W + ": name must be non-empty, without '/'");
  d.description = get_or<std::string>(j, "description", "", W);
  d.output_dir = base_dir / (j.contains("output_dir")
                                 ? std::filesystem::path(get<std::string>(j, "output_dir", W))
                                 : std::filesystem::path("out") / d.name);
  if (j.contains("material")) {
    parse_material(j["material"], d.material, W + ".material");
    // the law's own rubber rows and its Prony terms
    d.parameters = ParameterTable::defaults(d.material.form, d.material.prony_terms);
  }
  if (j.contains("parameters")) parse_parameters(j["parameters"], d.parameters, W + ".parameters");
  if (j.contains("drucker")) {
    check_keys(j["drucker"], {"constrain"}, W + ".drucker");
    d.drucker_constrain = get_or<bool>(j["drucker"], "constrain", false, W + ".drucker");
  }
  if (d.drucker_constrain && !(d.parameters.has("A1") && d.parameters.has("A2")))
    throw std::invalid_argument(W +
                                ".drucker.constrain: A1, A2 >= 0 is the Mooney-Rivlin "
                                "sufficient condition; form " +
                                models::to_string(d.material.form) + " has no A1, A2");
  if (d.drucker_constrain)
    for (const char* n : {"A1", "A2"}) {
      Parameter& p = d.parameters.at(n);
      p.lower = std::max(p.lower, 0.0);
    }
  d.parameters.validate();
  if (j.contains("optimizer")) parse_optimizer(j["optimizer"], d.optimizer, W + ".optimizer");

  const ExperimentDef::QuasiStatic guard_default =
      guard_policy(j, ExperimentDef::QuasiStatic::stop, W);
  if (!j.contains("experiments") || !j["experiments"].is_array() || j["experiments"].empty())
    throw std::invalid_argument(W + ": 'experiments' must be a non-empty array");
  std::set<std::string> names;
  for (const auto& e : j["experiments"])
    d.experiments.push_back(parse_experiment(e, d, guard_default, names, W));

  if (j.contains("stages")) {
    if (!j["stages"].is_array() || j["stages"].empty())
      throw std::invalid_argument(W + ": 'stages' must be a non-empty array");
    for (const auto& s : j["stages"]) d.stages.push_back(parse_stage(s, d, names, W));
  } else {
    StageDef st;
    st.name = "fit";
    st.optimizer = d.optimizer;
    d.stages.push_back(std::move(st));
  }
  return d;
}

void parse_material_object(const json& m, models::MaterialSet& material, const std::string& w) {
  parse_material(m, material, w);
}

void parse_parameter_rows(const json& ps, ParameterTable& table, const std::string& w) {
  parse_parameters(ps, table, w);
}

FitDefinition load_definition(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    throw io::InputError(file.string(), 0, "", io::InputRule::unreadable,
                         "cannot open fit definition");
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::exception& e) {
    // parse_error, or out_of_range for a number outside double range ("1e400"): both are the
    // file's fault (found by tests/fuzz/fuzz_fit_definition).
    throw io::InputError(file.string(), 0, "", io::InputRule::bad_metadata,
                         std::string("malformed fit definition JSON: ") + e.what());
  }
  return parse_definition(
      j, file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path());
}

}  // namespace calib::fit
