// A specimen Curve as CSV text and its calib/io/csv.hpp metadata "columns" object. Formatting
// only (no file I/O: calib/cli writes the files atomically with calib/io/atomic_file.hpp).
#pragma once

#include "specimens/specimen.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace calib::specimens {

// Header "name [unit]" per column (the unit decoration calib/io/csv.hpp reads), then one row per
// point, values with 9 significant digits. `only` selects and orders columns (empty: all).
std::string curve_csv(const Curve& c, const std::vector<std::string>& only = {});
// {"name": {"quantity": q, "unit": u}, ...} for the same columns; "quantity" only where the
// CSV reader knows it (stretch, strain, stress, force, displacement, time).
nlohmann::json curve_columns_json(const Curve& c, const std::vector<std::string>& only = {});
// The whole curve as {"columns": [{name, quantity, unit, values}]}.
nlohmann::json curve_json(const Curve& c);
nlohmann::json stats_json(const RunStats& s);
nlohmann::json setup_json(const Setup& s);
// A material's Prony terms (models/prony.hpp) into a metadata "parameters" object: prony_terms
// and its active prony_g<i>, prony_tau<i>_ms; nothing without terms (the object keeps its bytes).
void put_prony_parameters(nlohmann::json& parameters, const models::MaterialSet& m);

}  // namespace calib::specimens
