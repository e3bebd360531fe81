// How much of an impact's load over the static one is inertia and how much is rate ([KM07]
// part II asks it of the drop hammer and the gas gun; docs/calibration.md "The rate fit"), for
// a material with Prony terms (models/prony.hpp), at equal impactor displacement d:
//
//   static   F_s(d): the compression prism (the impacts' prism, walls and cords) loaded
//            quasi-statically (Setup::fast, explicit, passed by the quasi-static guard) with the
//            long-term material (models::long_term_material), i.e. a test slow against every tau;
//   elastic  F_e(d): the impact run with the long-term material (the same law as the static
//            reference, so F_e - F_s is only the accelerated masses: inertia);
//   rate     F_v(d): the impact run with the Prony terms; F_v - F_e is the viscous overstress.
//
//   F_v / F_s = 1 + (F_e - F_s) / F_s + (F_v - F_e) / F_s     (inertia %, rate % of static)
//
// Each load is the mean over d +- kWindow (rate_split.cpp: the gas gun's load oscillates with the
// stress waves in the prism).
//
// The long-term law, not the instantaneous one, is the rate-independent reference: the
// instantaneous constants are the response at t -> 0, already the fully "rate-stiffened" one, so
// with it the static reference and the inertia run would not share a law and the rate part
// would come out negative (relaxation from the instantaneous response, not stiffening over the
// static one).
//
// Example:
//   const auto split = calib::fit::impact_rate_split(material, {4, 6, 8, 10});
//   for (const auto& t : split.tests) ...  // t.rows[k].inertia_pct, t.rows[k].rate_pct
#pragma once

#include "models/material_set.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace calib::fit {

inline constexpr double kWindow = 1.0;  // mm, half-width of the displacement window

struct RateSplitRow {
  double displacement = 0.0;  // mm
  double static_kN = 0.0, elastic_kN = 0.0, viscous_kN = 0.0;
  double inertia_pct = 0.0, rate_pct = 0.0;  // % of the static load
};
struct RateSplitTest {
  std::string test;    // drop_hammer, gas_gun
  double speed = 0.0;  // m/s
  std::vector<RateSplitRow> rows;
  // Cost of the impact run with and without the Prony terms (long-term law).
  long steps_viscous = 0, steps_elastic = 0;
  double wall_viscous_s = 0.0, wall_elastic_s = 0.0;
};
struct RateSplit {
  std::vector<RateSplitTest> tests;
  long static_steps = 0;
  double static_wall_s = 0.0;
  std::string error;  // a run failed: its message (tests then empty)
};

// The split of both impacts at the given displacements (mm); five simulations, on up to
// `threads` threads side by side (0: OpenMP's default).
RateSplit impact_rate_split(const models::MaterialSet& m, const std::vector<double>& displacements,
                            int threads = 0);

// The split as a markdown section ("## Impact load: static, inertia and rate"): the table at
// every displacement and the runs' cost (fit report.md, `calib validate impact-split`).
std::string rate_split_markdown(const RateSplit& rs);
// The split as JSON ({"tests": [{"test", "rows": [...], steps, wall}], ...}; {"error"} if failed).
nlohmann::json rate_split_json(const RateSplit& rs);

}  // namespace calib::fit
