#include "specimens/curve_text.hpp"

#include "models/prony.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <string_view>

namespace calib::specimens {

namespace {
std::vector<const Column*> pick(const Curve& c, const std::vector<std::string>& only) {
  std::vector<const Column*> cols;
  if (only.empty())
    for (const auto& col : c.columns) cols.push_back(&col);
  else
    for (const auto& n : only) cols.push_back(&c.column(n));
  return cols;
}
bool reader_knows(std::string_view q) {
  constexpr std::array<std::string_view, 6> known{"stretch", "strain",       "stress",
                                                  "force",   "displacement", "time"};
  return std::find(known.begin(), known.end(), q) != known.end();
}
}  // namespace

std::string curve_csv(const Curve& c, const std::vector<std::string>& only) {
  const auto cols = pick(c, only);
  std::string s;
  for (std::size_t k = 0; k < cols.size(); ++k)
    s += (k ? "," : "") + cols[k]->name + " [" + cols[k]->unit + "]";
  s += "\n";
  char buf[64];
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (std::size_t k = 0; k < cols.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%s%.9g", k ? "," : "", cols[k]->values[i]);
      s += buf;
    }
    s += "\n";
  }
  return s;
}

nlohmann::json curve_columns_json(const Curve& c, const std::vector<std::string>& only) {
  nlohmann::json j = nlohmann::json::object();
  for (const Column* col : pick(c, only)) {
    nlohmann::json e{{"unit", col->unit}};
    if (reader_knows(col->quantity)) e["quantity"] = col->quantity;
    j[col->name] = e;
  }
  return j;
}

nlohmann::json curve_json(const Curve& c) {
  nlohmann::json cols = nlohmann::json::array();
  for (const auto& col : c.columns)
    cols.push_back({{"name", col.name},
                    {"quantity", col.quantity},
                    {"unit", col.unit},
                    {"values", col.values}});
  return {{"columns", cols}};
}

nlohmann::json stats_json(const RunStats& s) {
  return {{"solver", s.solver == Solver::static_equilibrium ? "static" : "explicit"},
          {"steps", s.steps},
          {"newton_iterations", s.newton_iterations},
          {"step_cuts", s.step_cuts},
          {"tangent_assemblies", s.tangent_assemblies},
          {"wall_seconds", s.wall_seconds},
          {"build_seconds", s.build_seconds},
          {"t_end_ms", s.t_end},
          {"dt_first_ms", s.dt_first},
          {"dt_smallest_ms", s.dt_smallest},
          {"energy_error", s.energy_error},
          {"kinetic_internal_max", s.kinetic_internal_max},
          {"kinetic_internal_raw_max", s.kinetic_internal_raw_max},
          {"cord_force_share", s.cord_force_share},
          {"cord_force_max_N", s.cord_force_max},
          {"volume_fraction_r", s.volume_fraction},
          {"reduced_density_g_per_mm3", s.reduced_density},
          {"cord_angle_deg", s.cord_angle_deg},
          {"hexes", s.hexes},
          {"cables", s.cables},
          {"nodes", s.nodes},
          {"cord_length_mm", s.cord_length},
          {"rubber_volume_mm3", s.rubber_volume},
          {"area0_mm2", s.area0},
          {"gauge_length_mm", s.gauge_length}};
}

nlohmann::json setup_json(const Setup& s) {
  nlohmann::json j{
      {"test", to_string(s.test)},
      {"dimensions_mm", {s.lx, s.ly, s.lz}},
      {"elements", {s.nx, s.ny, s.nz}},
      {"cords", to_string(s.cords)},
      {"cord_layers", s.cord_layers},
      {"cord_k", s.cord_k},
      {"cord_stride", s.cord_stride},
      {"specimen_angle_deg", s.specimen_angle_deg},
      {"cord_cut_length_mm", s.cord_cut_length},
      {"speed_m_per_s", s.speed},
      {"ramp_time_ms", s.ramp_time},
      {"friction", s.friction},
      {"solver", s.solver == Solver::explicit_dynamics ? "explicit" : "static"},
      {"tssfac", s.tssfac},
      {"step_estimate", s.step_estimate == fe::StepEstimate::global_lanczos ? "global_lanczos"
                        : s.step_estimate == fe::StepEstimate::lsdyna_face  ? "lsdyna_face"
                                                                            : "element_bound"},
      {"mass_damping_per_ms", s.mass_damping}};
  if (is_impact(s.test)) {
    j["impactor_mass_g"] = s.impactor_mass;
    j["max_displacement_mm"] = s.max_displacement;
  } else {
    j["max_strain"] = s.max_strain;
    // The laboratory speed whose rates a Prony history sees (Setup::test_speed); absent when
    // the run's own speed is meant, so sets made without it keep their bytes.
    if (s.test_speed > 0.0) j["test_speed_m_per_s"] = s.test_speed;
  }
  return j;
}

void put_prony_parameters(nlohmann::json& parameters, const models::MaterialSet& m) {
  if (m.prony_terms <= 0) return;
  parameters["prony_terms"] = m.prony_terms;
  for (const auto& lp : models::prony_parameters(m.prony_terms)) parameters[lp.name] = m.*lp.field;
}

}  // namespace calib::specimens
