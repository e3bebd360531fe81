// Shared harness of the CalculiX cross-check tests: one solver-neutral problem (mesh, split
// Mooney-Rivlin law, fixed DOFs, one node set pulled/pushed along one axis) turned into
//   * a ccx deck (decks/calculix.hpp), solved statically (*STATIC, NLGEOM), and
//   * a calib explicit model (calib/fe/model.hpp) loaded by a slow smooth velocity ramp,
// both giving load-displacement curves of the same loaded set, and the comparison metric
// "max |F_calib(u) - F_ccx(u)| over the ccx increments / max |F_ccx|" (the Done-when 2 % of
// peak). ccx missing: the test prints CALIB_SKIP (ctest SKIP_REGULAR_EXPRESSION) unless
// CALIB_REQUIRE_CCX is set, in which case it fails: CI installs calculix-ccx (README).
#pragma once

#include "calib/fe/model.hpp"
#include "decks/calculix.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace calib::test::ccx {

namespace cx = calib::specimens::calculix;

inline std::optional<std::filesystem::path> ccx_or_skip() {
  auto exe = cx::find_ccx();
  if (!exe) {
    if (std::getenv("CALIB_REQUIRE_CCX"))
      FAIL("ccx not found on PATH (or $CALIB_CCX) and CALIB_REQUIRE_CCX is set");
    std::printf(
        "CALIB_SKIP: CalculiX ccx is not installed (apt-get install calculix-ccx); cross-check not "
        "run\n");
  }
  return exe;
}

struct Curve {
  std::vector<double> u,
      F;  // displacement of the loaded set (mm), its reaction (N), same sign convention
};

// One load case, solver-neutral. DOF masks use calib's kDofX/Y/Z bits.
struct Problem {
  fe::Nodes nodes;
  fe::HexConnectivity hexes;
  models::MooneyRivlinSplit<double> law =
      models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
  double density = 1.02e-3;
  std::vector<std::pair<fe::NodeSet, unsigned>> fixed;  // held at zero displacement
  fe::NodeSet loaded;                                   // moved by `displacement` along `dof`
  int dof = 0;                                          // 0, 1, 2
  double displacement = 0.0;                            // mm at the end (sign = direction)
  unsigned loaded_fixed = 0;                            // other DOFs of `loaded` held at zero
};

inline cx::Deck to_deck(const Problem& p, cx::Element element, double max_increment) {
  cx::Deck d;
  d.coordinates = cx::coordinates_of(p.nodes);
  d.hexes = p.hexes;
  d.element = element;
  d.law = p.law;
  d.density = p.density;
  for (std::size_t i = 0; i < p.fixed.size(); ++i) {
    const std::string name = "FIX" + std::to_string(i);
    d.node_sets.push_back({name, p.fixed[i].first});
    for (int k = 0; k < 3; ++k)
      if (p.fixed[i].second & (1u << k)) d.fixed.push_back({name, k + 1, k + 1});
  }
  d.node_sets.push_back({"LOADED", p.loaded});
  for (int k = 0; k < 3; ++k)
    if (p.loaded_fixed & (1u << k)) d.fixed.push_back({"LOADED", k + 1, k + 1});
  d.prescribed.push_back({"LOADED", p.dof + 1, p.displacement});
  d.reaction_output = {"LOADED"};
  d.increments.initial = max_increment;
  d.increments.maximum = max_increment;
  return d;
}

struct CcxCurve {
  Curve curve;
  double wall_seconds = 0.0;
};

// u(t) = displacement * t: ramp amplitude of a *STATIC step (CalculiX manual, "Loading").
inline CcxCurve run_ccx(const Problem& p, const std::filesystem::path& exe, cx::Element element,
                        double max_increment) {
  const cx::RunResult r = cx::run(to_deck(p, element, max_increment), {.ccx = exe, .threads = 2});
  CcxCurve c;
  c.wall_seconds = r.wall_seconds;
  for (const auto& s : r.reactions("LOADED")) {
    c.curve.u.push_back(p.displacement * s.time / r.final_time);
    c.curve.F.push_back(s.value[p.dof]);
  }
  return c;
}

struct ExplicitCurve {
  Curve curve;
  double max_ke_ratio = 0.0;  // kinetic / internal energy once |u| > 10 % of the end displacement
  double wall_seconds = 0.0;
  long steps = 0;
};

// calib's explicit engine, quasi-static: velocity ramps up smoothly over t_ramp (no shock
// wave, boundary.hpp smooth_ramp), then stays at `speed` until the displacement is reached.
// Reaction = force the prescribed motion exerts on the model (model.hpp), the same quantity
// as ccx's RF on the loaded set. Bulk viscosity off: it only acts in dynamics and would bias
// a quasi-static comparison in compression.
inline ExplicitCurve run_explicit(const Problem& p, double speed, double t_ramp,
                                  int samples = 200) {
  fe::Model model;
  model.nodes() = p.nodes;
  model.add_hexes("rubber", p.hexes, p.law, p.density, fe::BulkViscosity{0.0, 0.0});
  for (const auto& [set, mask] : p.fixed) model.bc().fix(set, mask);
  if (p.loaded_fixed) model.bc().fix(p.loaded, p.loaded_fixed);
  const double dir = p.displacement > 0 ? 1.0 : -1.0;
  model.bc().prescribe_velocity(p.loaded, p.dof, fe::smooth_ramp(dir * speed, t_ramp));
  // Displacement of the ramp: v t - v t_ramp / 2 for t > t_ramp.
  const double t_end = std::abs(p.displacement) / speed + 0.5 * t_ramp;
  const fe::Index probe = p.loaded.front();
  const double X0 = p.nodes.X[p.dof][probe];
  ExplicitCurve out;
  const auto stats = model.run(t_end, fe::Output::every_time(t_end / samples), [&](fe::Model& m) {
    if (m.steps() == 0) return;
    const double u = m.position_at_output(probe, p.dof) - X0;
    out.curve.u.push_back(u);
    out.curve.F.push_back(m.reaction(p.loaded)[p.dof]);
    // Early on the internal energy (~u^2) is small against the steady kinetic energy (~v^2):
    // the ratio is meaningful once the specimen is loaded (the specimens' rule, specimen.hpp).
    const auto& e = m.energies();
    if (std::abs(u) > 0.1 * std::abs(p.displacement) && e.internal > 0)
      out.max_ke_ratio = std::max(out.max_ke_ratio, e.kinetic / e.internal);
  });
  out.wall_seconds = stats.wall_seconds;
  out.steps = stats.steps;
  return out;
}

// Linear interpolation of y(x) on a monotone (in |x|) sampled curve; nullopt outside.
inline std::optional<double> interpolate(const Curve& c, double u) {
  for (std::size_t i = 1; i < c.u.size(); ++i) {
    const double a = c.u[i - 1], b = c.u[i];
    if ((u - a) * (u - b) <= 0.0 && a != b) {
      const double w = (u - a) / (b - a);
      return c.F[i - 1] + w * (c.F[i] - c.F[i - 1]);
    }
  }
  return std::nullopt;
}

// The hexes whose centroid satisfies `keep`, with only their nodes, renumbered in the original
// node order: one part of a symmetric mesh (a quarter of the prism, calculix.hpp SymmetryPlane).
struct Submesh {
  std::vector<std::array<double, 3>> coordinates;
  fe::HexConnectivity hexes;
};
template <class Keep>
Submesh submesh(const std::vector<std::array<double, 3>>& X, const fe::HexConnectivity& hexes,
                Keep keep) {
  std::vector<fe::Index> renumber(X.size(), -1);
  Submesh out;
  for (const auto& h : hexes) {
    std::array<double, 3> c{0, 0, 0};
    for (fe::Index n : h)
      for (int k = 0; k < 3; ++k) c[k] += X[static_cast<std::size_t>(n)][k] / 8.0;
    if (!keep(c)) continue;
    out.hexes.push_back(h);
    for (fe::Index n : h) renumber[static_cast<std::size_t>(n)] = 0;
  }
  for (std::size_t i = 0; i < X.size(); ++i)
    if (renumber[i] == 0)
      renumber[i] = static_cast<fe::Index>(out.coordinates.size()), out.coordinates.push_back(X[i]);
  for (auto& h : out.hexes)
    for (fe::Index& n : h) n = renumber[static_cast<std::size_t>(n)];
  return out;
}

struct Comparison {
  double max_diff_of_peak = 0.0;  // max |F_a - F_b| / max |F_ref|
  double at_u = 0.0;
  int points = 0;
  double peak = 0.0;
};

// Compares `other` with `ref` at every ref sample whose displacement `other` covers.
inline Comparison compare(const Curve& ref, const Curve& other) {
  Comparison c;
  for (double F : ref.F) c.peak = std::max(c.peak, std::abs(F));
  for (std::size_t i = 0; i < ref.u.size(); ++i) {
    const auto Fo = interpolate(other, ref.u[i]);
    if (!Fo) continue;
    ++c.points;
    const double d = std::abs(*Fo - ref.F[i]) / c.peak;
    if (d > c.max_diff_of_peak) {
      c.max_diff_of_peak = d;
      c.at_u = ref.u[i];
    }
  }
  return c;
}

// Pointwise: max |F_other(u) / F_ref(u) - 1| over the ref samples whose |F_ref| is at least
// `floor` (same unit as F) and whose displacement `other` covers. For curves that span decades
// (compression from zero load), where "of peak" hides the early part of the curve; the floor
// leaves out what the caller shows to be noise of one curve.
struct Relative {
  double max_rel = 0.0;  // signed value at the worst point: other above ref > 0
  double at_u = 0.0;
  int points = 0;
  double worst() const { return std::abs(max_rel); }
};
inline Relative compare_relative(const Curve& ref, const Curve& other, double floor = 0.0) {
  Relative r;
  for (std::size_t i = 0; i < ref.u.size(); ++i) {
    const auto Fo = interpolate(other, ref.u[i]);
    if (!Fo || std::abs(ref.F[i]) < floor || ref.F[i] == 0.0) continue;
    ++r.points;
    const double rel = *Fo / ref.F[i] - 1.0;
    if (std::abs(rel) > r.worst()) r.max_rel = rel, r.at_u = ref.u[i];
  }
  return r;
}

inline void print_curves(const char* label, const Curve& ref, const Curve& other) {
  if (!std::getenv("CALIB_TEST_VERBOSE")) return;
  for (std::size_t i = 0; i < ref.u.size(); ++i) {
    const auto Fo = interpolate(other, ref.u[i]);
    std::printf("%s u %9.4f ccx %12.5f calib %12.5f\n", label, ref.u[i], ref.F[i], Fo ? *Fo : NAN);
  }
}

}  // namespace calib::test::ccx
