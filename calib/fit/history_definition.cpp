#include "calib/fit/history_definition.hpp"

#include "calib/fit/definition.hpp"
#include "calib/fit/registry.hpp"
#include "calib/io/csv.hpp"
#include "calib/io/error.hpp"
#include "models/prony.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace calib::fit {
namespace {

using nlohmann::json;

double number_or(const json& j, const char* key, double def, const std::string& w) {
  if (!j.contains(key)) return def;
  if (!j[key].is_number()) throw std::invalid_argument(w + ": '" + key + "' must be a number");
  return j[key].get<double>();
}

template <class T> T integer_or(const json& j, const char* key, T def, const std::string& w) {
  if (!j.contains(key)) return def;
  if (!j[key].is_number()) throw std::invalid_argument(w + ": '" + key + "' must be an integer");
  return integer_value<T>(j[key], w + ": '" + key + "'");
}

std::string string_or(const json& j, const char* key, const std::string& def,
                      const std::string& w) {
  if (!j.contains(key)) return def;
  if (!j[key].is_string()) throw std::invalid_argument(w + ": '" + key + "' must be a string");
  return j[key].get<std::string>();
}

void parse_optimizer(const json& j, HistoryFitOptions& o, const std::string& w) {
  check_keys(j,
             {"max_iterations", "function_tolerance", "gradient_tolerance", "parameter_tolerance",
              "substeps", "threads"},
             w);
  o.max_iterations = integer_or<int>(j, "max_iterations", o.max_iterations, w);
  o.function_tolerance = number_or(j, "function_tolerance", o.function_tolerance, w);
  o.gradient_tolerance = number_or(j, "gradient_tolerance", o.gradient_tolerance, w);
  o.parameter_tolerance = number_or(j, "parameter_tolerance", o.parameter_tolerance, w);
  o.substeps = integer_or<int>(j, "substeps", o.substeps, w);
  o.threads = integer_or<int>(j, "threads", o.threads, w);
  if (o.max_iterations < 0 || o.substeps < 1 || o.threads < 1 || !(o.function_tolerance > 0) ||
      !(o.gradient_tolerance > 0) || !(o.parameter_tolerance > 0))
    throw std::invalid_argument(w +
                                ": need max_iterations >= 0, substeps >= 1, threads >= 1 "
                                "and positive tolerances");
}

void parse_sampling(const json& j, HistorySampling& s, const std::string& w) {
  check_keys(j, {"points", "ramp_points", "hold_points"}, w);
  s.points = integer_or<std::size_t>(j, "points", s.points, w);
  s.ramp_points = integer_or<std::size_t>(j, "ramp_points", s.ramp_points, w);
  s.hold_points = integer_or<std::size_t>(j, "hold_points", s.hold_points, w);
  if (s.points < 3 || s.ramp_points < 2 || s.hold_points < 2)
    throw std::invalid_argument(w + ": need points >= 3, ramp_points >= 2, hold_points >= 2");
}

// The row whose time is nearest to t (times ascending).
std::size_t nearest_row(const std::vector<double>& time, double t) {
  const auto it = std::lower_bound(time.begin(), time.end(), t);
  if (it == time.begin()) return 0;
  if (it == time.end()) return time.size() - 1;
  const std::size_t k = static_cast<std::size_t>(it - time.begin());
  return (t - time[k - 1] <= time[k] - t) ? k - 1 : k;
}

// The curve of one "curves" entry: read, offset removed, sampled.
void add_curve(HistoryDefinition& d, const json& e, std::size_t index) {
  const std::string w = "history definition.curves[" + std::to_string(index) + "]";
  if (!e.is_object()) throw std::invalid_argument(w + ": must be an object");
  check_keys(e, {"csv", "kind", "group", "weight"}, w);
  HistorySource src;
  src.csv = string_or(e, "csv", "", w);
  if (src.csv.empty()) throw std::invalid_argument(w + ": 'csv' is required");
  src.path = d.base_dir / src.csv;
  HistoryCurve c;
  c.kind = string_or(e, "kind", "", w);
  if (c.kind != "loading_unloading" && c.kind != "relaxation")
    throw std::invalid_argument(w + ": 'kind' must be loading_unloading or relaxation");
  c.group = string_or(e, "group", c.kind, w);
  c.weight = number_or(e, "weight", 1.0, w);
  if (!(c.weight > 0.0) || !std::isfinite(c.weight))
    throw std::invalid_argument(w + ": 'weight' must be positive");
  // The label: folder and file name, enough to tell the curves apart.
  const std::filesystem::path rel(src.csv);
  c.label = (rel.parent_path().filename() / rel.filename()).generic_string();

  io::NominalSpec ns;
  if (d.gauge_length_mm > 0.0) ns.gauge_length_mm = d.gauge_length_mm;
  if (d.area_mm2 > 0.0) ns.area_mm2 = d.area_mm2;
  ns.gauge_length_name = "history definition: /specimen/gauge_length_mm";
  ns.area_name = "history definition: /specimen/area_mm2";
  const io::StretchHistory h = io::read_stretch_history(src.path, ns);
  src.rows = h.time_ms.size();
  src.conversion = h.conversion;
  src.offset_MPa = d.force_offset == "first_row" ? h.stress.front() : 0.0;
  const auto peak = std::max_element(h.stretch.begin(), h.stretch.end()) - h.stretch.begin();
  src.peak_stretch = h.stretch[static_cast<std::size_t>(peak)];
  src.peak_time_ms = h.time_ms[static_cast<std::size_t>(peak)];

  double pmax = 0.0;
  for (const std::size_t k : sample_rows(h, c.kind, d.sampling)) {
    c.time_ms.push_back(h.time_ms[k]);
    c.stretch.push_back(h.stretch[k]);
    c.stress.push_back(h.stress[k] - src.offset_MPa);
    c.lines.push_back(h.lines[k]);
    pmax = std::max(pmax, std::abs(c.stress.back()));
  }
  c.norm = d.normalize && pmax > 0.0 ? pmax : 1.0;
  if (c.kind == "loading_unloading" && d.slack_below > 0.0)
    for (std::size_t k = 0; k < c.stress.size(); ++k)
      if (c.time_ms[k] > src.peak_time_ms && c.stress[k] < d.slack_below * pmax) {
        c.fitted = k;
        break;
      }
  d.curves.push_back(std::move(c));
  d.sources.push_back(std::move(src));
}

}  // namespace

std::vector<std::size_t> sample_rows(const io::StretchHistory& h, const std::string& kind,
                                     const HistorySampling& s) {
  const std::vector<double>& t = h.time_ms;
  const std::size_t n = t.size();
  if (n == 0) return {};
  const std::size_t peak = static_cast<std::size_t>(
      std::max_element(h.stretch.begin(), h.stretch.end()) - h.stretch.begin());
  std::set<std::size_t> rows{0, n - 1, peak};
  if (kind == "relaxation") {
    for (std::size_t k = 0; k < s.ramp_points; ++k)
      rows.insert(nearest_row(t, t[0] + (t[peak] - t[0]) * double(k) / double(s.ramp_points - 1)));
    if (peak + 1 < n) {
      // log-spaced from the first sample after the peak to the end of the record
      const double a = t[peak + 1] - t[peak], b = t[n - 1] - t[peak];
      for (std::size_t k = 0; k < s.hold_points; ++k)
        rows.insert(
            nearest_row(t, t[peak] + a * std::pow(b / a, double(k) / double(s.hold_points - 1))));
    }
  } else {
    for (std::size_t k = 0; k < s.points; ++k)
      rows.insert(nearest_row(t, t[0] + (t[n - 1] - t[0]) * double(k) / double(s.points - 1)));
  }
  return {rows.begin(), rows.end()};
}

HistoryDefinition parse_history_definition(const json& j, const std::filesystem::path& base_dir) {
  const std::string W = "history definition";
  if (!j.is_object()) throw std::invalid_argument(W + ": must be a JSON object");
  check_keys(j,
             {"name", "description", "output_dir", "material", "parameters", "specimen",
              "force_offset", "normalize", "slack_below", "sampling", "curves", "optimizer"},
             W);
  HistoryDefinition d;
  d.source = j;
  d.base_dir = base_dir;
  d.name = string_or(j, "name", "", W);
  if (d.name.empty() || d.name.find('/') != std::string::npos)
    throw std::invalid_argument(W + ": 'name' must be non-empty, without '/'");
  d.description = string_or(j, "description", "", W);
  d.output_dir = base_dir / std::filesystem::path(string_or(j, "output_dir", "out/" + d.name, W));
  if (!j.contains("material"))
    throw std::invalid_argument(W + ": 'material' with form and prony_terms is required");
  parse_material_object(j["material"], d.material, W + ".material");
  d.parameters = ParameterTable::defaults(d.material.form, d.material.prony_terms);
  if (j.contains("parameters"))
    parse_parameter_rows(j["parameters"], d.parameters, W + ".parameters");
  d.parameters.validate();
  if (const auto e = models::prony_error(d.parameters.apply(d.material)))
    throw std::invalid_argument(W + ".parameters: " + *e);
  if (j.contains("specimen")) {
    const json& s = j["specimen"];
    check_keys(s, {"gauge_length_mm", "area_mm2"}, W + ".specimen");
    d.gauge_length_mm = number_or(s, "gauge_length_mm", 0.0, W + ".specimen");
    d.area_mm2 = number_or(s, "area_mm2", 0.0, W + ".specimen");
    if (!(d.gauge_length_mm > 0.0) || !(d.area_mm2 > 0.0))
      throw std::invalid_argument(W + ".specimen: gauge_length_mm and area_mm2 must be > 0");
  }
  d.force_offset = string_or(j, "force_offset", d.force_offset, W);
  if (d.force_offset != "first_row" && d.force_offset != "none")
    throw std::invalid_argument(W + ": 'force_offset' must be first_row or none");
  if (j.contains("normalize")) {
    if (!j["normalize"].is_boolean())
      throw std::invalid_argument(W + ": 'normalize' must be true or false");
    d.normalize = j["normalize"].get<bool>();
  }
  d.slack_below = number_or(j, "slack_below", 0.0, W);
  if (!(d.slack_below >= 0.0 && d.slack_below < 1.0))
    throw std::invalid_argument(W + ": 'slack_below' must lie in [0, 1)");
  if (j.contains("sampling")) parse_sampling(j["sampling"], d.sampling, W + ".sampling");
  if (j.contains("optimizer")) parse_optimizer(j["optimizer"], d.optimizer, W + ".optimizer");
  if (!j.contains("curves") || !j["curves"].is_array() || j["curves"].empty())
    throw std::invalid_argument(W + ": 'curves' must be a non-empty array");
  for (std::size_t i = 0; i < j["curves"].size(); ++i) add_curve(d, j["curves"][i], i);
  return d;
}

HistoryDefinition load_history_definition(const std::filesystem::path& file) {
  const json j = io::read_json_file(file, "history definition");
  HistoryDefinition d = parse_history_definition(
      j, file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path());
  d.file = file;
  return d;
}

}  // namespace calib::fit
