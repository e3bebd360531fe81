#include "calib/fit/registry.hpp"

#include "calib/fe/failure.hpp"
#include "calib/fit/stopwatch.hpp"
#include "models/homogeneous.hpp"
#include "models/rubber_law.hpp"
#include "specimens/homogeneous_block.hpp"
#include "specimens/specimen.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace calib::fit {

void SpecimenRegistry::add(SpecimenKind kind) { kinds_[kind.name] = std::move(kind); }

const SpecimenKind& SpecimenRegistry::at(const std::string& name) const {
  auto it = kinds_.find(name);
  if (it == kinds_.end()) {
    std::string list;
    for (const auto& [n, k] : kinds_) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown specimen '" + name + "' (known: " + list + ")");
  }
  return it->second;
}

std::vector<std::string> SpecimenRegistry::names() const {
  std::vector<std::string> n;
  for (const auto& [k, v] : kinds_) n.push_back(k);
  return n;
}

void check_keys(const nlohmann::json& j, const std::vector<std::string>& allowed,
                const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": must be a JSON object");
  for (const auto& [k, v] : j.items())
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw std::invalid_argument(where + ": unknown key '" + k + "' (allowed: " + list + ")");
    }
}

namespace {

models::Mode mode_setting(const nlohmann::json& s, const std::string& where) {
  models::Mode m = models::Mode::uniaxial;
  if (s.contains("mode")) {
    if (!s["mode"].is_string() || !models::parse_mode(s["mode"].get<std::string>(), m))
      throw std::invalid_argument(where + ": mode must be uniaxial, equibiaxial or planar");
  }
  return m;
}

template <class T>
T setting_or(const nlohmann::json& s, const char* key, T def, const std::string& where) {
  if (!s.contains(key)) return def;
  try {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>)
      return integer_value<T>(s[key], where + ": setting '" + key + "'");
    else
      return s[key].get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(where + ": setting '" + key + "' has the wrong type");
  }
}

SpecimenKind homogeneous_kind() {
  SpecimenKind k{"homogeneous",
                 "closed-form homogeneous response of the rubber law (models/homogeneous.hpp)",
                 "stretch",
                 "stress",
                 {}};
  k.make = [](const nlohmann::json& s) -> Simulator {
    const std::string where = "specimen homogeneous";
    check_keys(s, {"mode", "compressible"}, where + " settings");
    const models::Mode mode = mode_setting(s, where);
    const bool compressible = setting_or<bool>(s, "compressible", true, where);
    return [mode, compressible](const models::MaterialSet& m, const std::vector<double>& x) {
      // A closed form of stretch alone has no clock (docs/theory.md 1.9).
      if (m.prony_terms > 0)
        throw std::invalid_argument(
            "specimen homogeneous: the closed form is rate-independent and cannot run Prony "
            "terms; use the FE block (fe_block) or a time-history specimen");
      SimOutput out;
      out.y.reserve(x.size());
      const models::RubberLaw law = models::rubber_law(m);
      for (double l : x)
        out.y.push_back(std::visit(
            [&](const auto& rubber) {
              if (std::abs(l - 1.0) < 1e-12) return 0.0;
              if (!compressible) return rubber.nominal_incompressible(mode, l);
              return models::homogeneous_compressible(mode, rubber, l).P;
            },
            law));
      return out;
    };
  };
  return k;
}

SpecimenKind fe_block_kind() {
  SpecimenKind k{
      "fe_homogeneous_block",
      "explicit FE hex block in homogeneous deformation (specimens/homogeneous_block.hpp)",
      "stretch",
      "stress",
      {}};
  k.make = [](const nlohmann::json& s) -> Simulator {
    const std::string where = "specimen fe_homogeneous_block";
    check_keys(s, {"mode", "cells", "transits", "output_points", "ramp_fraction"},
               where + " settings");
    specimens::BlockSetup b;
    b.mode = mode_setting(s, where);
    b.cells = setting_or<int>(s, "cells", b.cells, where);
    b.transits = setting_or<double>(s, "transits", b.transits, where);
    b.output_points = setting_or<int>(s, "output_points", b.output_points, where);
    b.ramp_fraction = setting_or<double>(s, "ramp_fraction", b.ramp_fraction, where);
    if (b.cells < 1 || b.transits < 5.0 || b.output_points < 2 ||
        !(b.ramp_fraction > 0 && b.ramp_fraction < 1))
      throw std::invalid_argument(
          where + ": need cells >= 1, transits >= 5, output_points >= 2, 0 < ramp_fraction < 1");
    return [b](const models::MaterialSet& m, const std::vector<double>& x) {
      const auto t0 = std::chrono::steady_clock::now();
      SimOutput out;
      out.y.assign(x.size(), 0.0);
      // Tension and compression points are two runs (each from the reference state).
      const double xmax = *std::max_element(x.begin(), x.end()),
                   xmin = *std::min_element(x.begin(), x.end());
      for (int side = 0; side < 2; ++side) {
        const double end = side == 0 ? xmax : xmin;
        if (side == 0 ? end <= 1.0 + 1e-9 : end >= 1.0 - 1e-9) continue;
        specimens::BlockSetup bs = b;
        // Overshoot slightly: the recorded curve ends a fraction of an output interval early.
        bs.stretch_end = 1.0 + (end - 1.0) * 1.02;
        const auto r = specimens::simulate_homogeneous_block(m, bs);
        out.steps += r.steps;
        for (std::size_t i = 0; i < x.size(); ++i)
          if (side == 0 ? x[i] > 1.0 : x[i] < 1.0) out.y[i] = r.stress_at(x[i]);
      }
      out.wall_seconds = seconds_since(t0);
      return out;
    };
  };
  return k;
}

SpecimenKind cord_sheet_kind() {
  SpecimenKind k{"cord_sheet_analytic",
                 "uniaxial tension in x of incompressible MR rubber with affine tension-only cords "
                 "at cord_angle_deg "
                 "(cords_per_mm2 through the reference cross-section): P = P_MR + n E A (lc - 1)+ "
                 "l cos^2(th) / lc",
                 "stretch",
                 "stress",
                 {}};
  k.make = [](const nlohmann::json& s) -> Simulator {
    const std::string where = "specimen cord_sheet_analytic";
    check_keys(s, {"cords_per_mm2"}, where + " settings");
    const double n = setting_or<double>(s, "cords_per_mm2", 0.05, where);
    if (!(n > 0.0)) throw std::invalid_argument(where + ": cords_per_mm2 must be > 0");
    return [n](const models::MaterialSet& m, const std::vector<double>& x) {
      SimOutput out;
      const double th = m.cord_angle_deg * std::numbers::pi / 180.0, c = std::cos(th),
                   sn = std::sin(th);
      for (double l : x) {
        const double lt = 1.0 / std::sqrt(l);  // lateral stretch (incompressible uniaxial)
        const double lc = std::sqrt(l * l * c * c + lt * lt * sn * sn);
        const double F = m.cord_E * m.cord_area * std::max(lc - 1.0, 0.0);
        const double rubber =
            std::abs(l - 1.0) < 1e-12
                ? 0.0
                : models::nominal_stress_incompressible(models::Mode::uniaxial, m.A1, m.A2, l);
        out.y.push_back(rubber + n * F * l * c * c / lc);
      }
      return out;
    };
  };
  return k;
}

SpecimenKind paper_kind(specimens::Test test) {
  const bool impact = specimens::is_impact(test);
  SpecimenKind k{specimens::to_string(test),
                 std::string("[KM07] virtual test ") + specimens::to_string(test) +
                     " (specimens/specimen.hpp)",
                 impact ? "displacement" : "strain",
                 impact ? "force" : "stress",
                 {}};
  k.make = [test, impact](const nlohmann::json& s) -> Simulator {
    const std::string where = std::string("specimen ") + specimens::to_string(test);
    check_keys(s,
               {"setup", "speed", "cords", "solver", "refine", "output_points", "mass_damping",
                "friction", "cord_layers", "ramp_time", "specimen_angle_deg", "cord_cut_length",
                "test_speed_mm_per_s"},
               where + " settings");
    const std::string base = setting_or<std::string>(s, "setup", "fast", where);
    if (base != "fast" && base != "paper")
      throw std::invalid_argument(where + ": setup must be fast or paper");
    specimens::Setup st =
        base == "fast" ? specimens::Setup::fast(test) : specimens::Setup::paper(test);
    if (s.contains("refine")) st = st.refined(setting_or<int>(s, "refine", 1, where));
    st.speed = setting_or<double>(s, "speed", st.speed, where);
    if (s.contains("cords"))
      st.cords = specimens::placement_from_string(setting_or<std::string>(s, "cords", "", where));
    if (s.contains("solver")) {
      const std::string sv = setting_or<std::string>(s, "solver", "", where);
      if (sv == "explicit")
        st.solver = specimens::Solver::explicit_dynamics;
      else if (sv == "static")
        st.solver = specimens::Solver::static_equilibrium;
      else
        throw std::invalid_argument(where + ": solver must be explicit or static");
    }
    const bool points_given = s.contains("output_points");
    st.output_points = setting_or<int>(s, "output_points", st.output_points, where);
    st.mass_damping = setting_or<double>(s, "mass_damping", st.mass_damping, where);
    st.friction = setting_or<double>(s, "friction", st.friction, where);
    st.cord_layers = setting_or<int>(s, "cord_layers", st.cord_layers, where);
    st.ramp_time = setting_or<double>(s, "ramp_time", st.ramp_time, where);
    st.specimen_angle_deg =
        setting_or<double>(s, "specimen_angle_deg", st.specimen_angle_deg, where);
    st.cord_cut_length = setting_or<double>(s, "cord_cut_length", st.cord_cut_length, where);
    if (!(st.cord_cut_length >= 0.0))
      throw std::invalid_argument(where + ": cord_cut_length must be >= 0 (mm)");
    // The laboratory speed a Prony history sees (Setup::test_speed, mm/ms; here mm/s as the
    // laboratory states it); impacts run at their own speed and refuse it.
    if (s.contains("test_speed_mm_per_s")) {
      const double v = setting_or<double>(s, "test_speed_mm_per_s", 0.0, where);
      if (impact || !(v > 0.0) || !std::isfinite(v))
        throw std::invalid_argument(where +
                                    ": test_speed_mm_per_s must be > 0 and only for quasi-static "
                                    "tests (impacts run at their own speed)");
      st.test_speed = v * 1e-3;
    }
    return [st, impact, points_given](const models::MaterialSet& m, const std::vector<double>& x) {
      specimens::Setup run = st;
      // The simulated curve at least as finely sampled as the data (unless the settings say
      // output_points): each output point is a bin average, and linear interpolation between
      // bins coarser than the data misses the curvature of the loading's start. With 81 bins
      // against the 401 points of experiments/tyre_synthetic the first points of each curve
      // are 5-90 % off in relative terms, the residual scatter comes out 2.4 % for 2 % noise,
      // and on noise-free curves the fit moves the cord area by +0.5 %. Explicit
      // only: for the static solver the output points are its load steps (Newton solves).
      if (!points_given && run.solver == specimens::Solver::explicit_dynamics)
        run.output_points = std::max(run.output_points, static_cast<int>(x.size()));
      double xmax = 0.0;
      for (double v : x) xmax = std::max(xmax, std::abs(v));
      // Keep the set-up's own end (so a curve made with it is reproduced run for run) unless the
      // data go further; then run a little past the last point so interpolation never clamps.
      if (impact)
        run.max_displacement = std::max(run.max_displacement, 1.02 * xmax);
      else
        run.max_strain = std::max(run.max_strain, 1.02 * xmax);
      models::MaterialSet mm = m;
      mm.cord_layers = run.cord_layers;
      const auto r = specimens::simulate(mm, run);
      SimOutput out;
      const std::string xc = impact ? "displacement" : "strain", yc = impact ? "load" : "stress";
      const double f = r.curve.column(yc).unit == "kN" ? 1e3 : 1.0;  // internal force unit N
      for (double v : x) out.y.push_back(f * r.curve.interpolate(xc, yc, v));
      out.steps = r.stats.steps;
      out.wall_seconds = r.stats.wall_seconds + r.stats.build_seconds;
      out.volume_fraction = r.stats.volume_fraction;
      if (!impact && !r.stats.verdict.quasi_static) {
        const auto& v = r.stats.verdict;
        out.quasi_static_until = v.lost_at_strain;
        out.quasi_static_reason = std::string(specimens::to_string(v.reason)) + ": " + v.detail;
        out.ends_early = v.reason == specimens::QuasiStaticLoss::newton_failure;
      }
      return out;
    };
  };
  return k;
}

}  // namespace

SpecimenRegistry default_registry() {
  SpecimenRegistry r;
  r.add(homogeneous_kind());
  r.add(fe_block_kind());
  r.add(cord_sheet_kind());
  for (auto t : {specimens::Test::tension_x, specimens::Test::tension_y,
                 specimens::Test::compression_prism, specimens::Test::compression_cylinder,
                 specimens::Test::drop_hammer, specimens::Test::gas_gun})
    r.add(paper_kind(t));
  return r;
}

}  // namespace calib::fit
