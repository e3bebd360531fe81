#include "calib/io/params.hpp"

#include "calib/io/error.hpp"

#include <nlohmann/json.hpp>

#include <fstream>

namespace calib::io {

models::MaterialSet read_material_params(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "", InputRule::unreadable, "cannot open the parameter file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file, 0, "", InputRule::bad_metadata, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(file, 0, "", InputRule::bad_metadata, "must be a JSON object");
  const nlohmann::json& p = j.contains("parameters") && j["parameters"].is_object() ? j["parameters"] : j;
  models::MaterialSet m;
  auto num = [&](const char* key, double& out) {
    if (!p.contains(key)) return;
    const nlohmann::json& v = p[key].is_object() && p[key].contains("value") ? p[key]["value"] : p[key];
    if (!v.is_number())
      throw InputError(file, 0, std::string("/") + key, InputRule::bad_metadata, "must be a number or {\"value\": number}");
    out = v.get<double>();
  };
  num("A1", m.A1);
  num("A2", m.A2);
  num("nu", m.nu);
  num("cord_E", m.cord_E);
  num("cord_area", m.cord_area);
  num("cord_angle_deg", m.cord_angle_deg);
  num("rho0", m.rho0);
  if (p.contains("form")) {
    const std::string f = p["form"].is_string() ? p["form"].get<std::string>() : "";
    if (f == "mat027") m.form = models::RubberForm::mat027;
    else if (f == "split") m.form = models::RubberForm::split;
    else throw InputError(file, 0, "/form", InputRule::bad_metadata, "must be \"mat027\" or \"split\"");
  }
  return m;
}

}  // namespace calib::io
