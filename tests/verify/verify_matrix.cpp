// The verification matrix of the quasi-static virtual tests (docs/verification-matrix.md):
// every specimen x wall friction x cord placement x loading x solver that a user can drive
// through `calib simulate`, each over the specimen's whole range, against an independent
// reference:
//   closed form  the homogeneous compressible uniaxial state of the same law (models/
//                homogeneous.hpp) where the test's state is homogeneous: a rubber-only block or
//                cylinder between frictionless platens;
//   ccx          CalculiX 2.20 on the same mesh, the deck `calib export-deck --format calculix`
//                writes (decks/decks.hpp: same nodes, hexes, cords, grips or platens),
//                *STATIC with NLGEOM. Tension: C3D8I; compression: C3D8R (the element the
//                CalculiX cross-checks of tests/specimens found reliable in compression).
// A row compares the calib curve with the reference at every reference point of the compared
// range by the pointwise relative difference |s_calib - s_ref| / max(|s_ref|, floor), floor =
// 2 % of the largest |s_ref| of the range (below it the curves are near zero and an absolute
// measure is the meaningful one); the compared range ends where the reference ends (ccx's last
// converged increment) or where the calib run stops being the test it stands for
// (quasi_static_end below), whichever comes first.
//
// Usage:
//   verify_matrix [--specimen NAME]... [--subset default|all] [--out FILE.md] [--ccx-threads N]
//   [--verbose]
// Prints the table (markdown) and exits 1 if a row is outside its tolerance.
#include "models/homogeneous.hpp"
#include "models/mooney_rivlin.hpp"
#include "decks/calculix.hpp"
#include "decks/decks.hpp"
#include "specimens/specimen.hpp"
#include "calib/io/atomic_file.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace {

namespace sp = calib::specimens;
namespace cx = calib::specimens::calculix;
namespace md = calib::models;
namespace fe = calib::fe;

enum class Loading { fast, paper };
enum class Reference { closed_form, ccx };

struct Row {
  sp::Test test;
  double friction;
  sp::CordPlacement cords;
  Loading loading;
  sp::Solver solver;
};

const char* name(Loading l) { return l == Loading::fast ? "fast" : "paper"; }
const char* name(sp::Solver s) {
  return s == sp::Solver::explicit_dynamics ? "explicit" : "static";
}

bool compression(sp::Test t) {
  return t == sp::Test::compression_prism || t == sp::Test::compression_cylinder;
}

Reference reference_of(const Row& r) {
  return compression(r.test) && r.friction == 0.0 && r.cords == sp::CordPlacement::none
             ? Reference::closed_form
             : Reference::ccx;
}

// The matrix's material: [KM07] Table 1 in the split form, the form the CalculiX deck writes
// exactly (*HYPERELASTIC, MOONEY-RIVLIN: C10, C01, D1), so that calib and ccx solve one law.
md::MaterialSet material() {
  md::MaterialSet m;
  m.form = md::RubberForm::split;
  return m;
}

sp::Setup setup_of(const Row& r) {
  sp::Setup s = r.loading == Loading::fast ? sp::Setup::fast(r.test) : sp::Setup::paper(r.test);
  s.cords = r.cords;
  s.friction = r.friction;
  s.solver = r.solver;
  return s;
}

struct Series {
  std::vector<double> strain, stress;
};

double interpolate(const Series& s, double x) {
  if (s.strain.empty()) return NAN;
  if (x <= s.strain.front()) return s.stress.front();
  if (x >= s.strain.back()) return s.stress.back();
  const auto it = std::upper_bound(s.strain.begin(), s.strain.end(), x);
  const std::size_t i = std::size_t(it - s.strain.begin());
  const double t = (x - s.strain[i - 1]) / (s.strain[i] - s.strain[i - 1]);
  return s.stress[i - 1] + t * (s.stress[i] - s.stress[i - 1]);
}

Series series_of(const sp::Curve& c) {
  return {c.column("strain").values, c.column("stress").values};
}

// The homogeneous closed form at the specimen's strains: nominal stress of uniaxial compression
// (stretch 1 - strain), positive in compression as the specimens' curves.
Series closed_form(const md::MaterialSet& m, double max_strain, int points) {
  const auto law = md::MooneyRivlinSplit<double>::from_nu(m.A1, m.A2, m.nu);
  Series s;
  for (int i = 1; i <= points; ++i) {
    const double e = max_strain * i / points;
    s.strain.push_back(e);
    s.stress.push_back(-md::homogeneous_compressible(md::Mode::uniaxial, law, 1.0 - e).P);
  }
  return s;
}

struct CcxReference {
  Series curve;
  double final_strain = 0.0, wall_seconds = 0.0;
  bool completed = true;
  bool crossed = false;  // a free node crossed a bonded platen's plane at final_strain
  std::string error;
};

// increment: ccx's *STATIC increment (step time 0..1 over the range), also the reference's
// point spacing: 0.01 for the whole matrix, 0.05 for the default suite's subset (5x cheaper,
// 15-19 points in the compared range).
CcxReference run_ccx(const md::MaterialSet& m, const sp::Setup& setup,
                     const std::filesystem::path& exe, int threads, double increment) {
  sp::CalculixDeckOptions o;
  o.element = compression(setup.test) ? cx::Element::C3D8R : cx::Element::C3D8I;
  o.increment = increment;
  CcxReference out;
  try {
    cx::Deck deck = sp::calculix_specimen_deck(m, setup, o);
    // Bonded platens have no contact for the free faces: the deck is the test only while no
    // free node has crossed a platen plane (the bulging sides fold onto the platens at large
    // strain, which the specimen's rigid walls stop and the bonded deck does not).
    const bool bonded = compression(setup.test) && setup.friction > 0.0;
    const sp::Built b = sp::build(m, setup);
    fe::NodeSet free_nodes;
    if (bonded) {
      std::vector<char> on_platen(b.model.nodes().size(), 0);
      for (fe::Index n : b.load_nodes) on_platen[n] = 1;
      for (fe::Index n : b.support_nodes) on_platen[n] = 1;
      for (fe::Index n = 0; n < fe::Index(on_platen.size()); ++n)
        if (!on_platen[n]) free_nodes.push_back(n);
      deck.node_sets.push_back({"FREE", free_nodes});
      deck.displacement_output.push_back("FREE");
    }
    const cx::RunResult r = cx::run(
        deck,
        {.ccx = exe, .threads = threads, .timeout_seconds = 1800.0, .accept_incomplete = true});
    const sp::Curve c = sp::curve_from_calculix(r, m, setup);
    out.curve = series_of(c);
    out.final_strain = setup.max_strain * r.final_time;
    if (bonded) {
      // Platen planes: the support face at z = z_bottom, the loaded face at z_top - strain * H.
      const auto& X = b.model.nodes().X;
      const double z_bottom = X[2][b.support_nodes.front()], z_top = X[2][b.load_nodes.front()];
      const double tol = 1e-6 * b.gauge_length;
      for (const auto& [id, samples] : r.dat.displacements.at("FREE")) {
        const fe::Index n = fe::Index(id - 1);  // ccx ids are calib's + 1 (calculix.hpp)
        for (const auto& smp : samples) {
          const double z = X[2][n] + smp.value[2];
          const double strain = setup.max_strain * smp.time;
          if (z < z_bottom - tol || z > z_top - strain * b.gauge_length + tol) {
            out.final_strain = std::min(out.final_strain, strain);
            out.crossed = true;
            break;
          }
        }
      }
    }
    out.wall_seconds = r.wall_seconds;
    out.completed = r.completed;
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

// Where the calib run stops being the quasi-static test: the run's own verdict
// (specimens::judge_quasi_static, RunStats::verdict: excess kinetic energy, a load drop, a
// Newton failure or a tangent that is not positive definite), compared up to the output point
// before the one at which it trips; the end of the run if it never does.
double quasi_static_end(const sp::Result& res) {
  const auto& e = res.curve.column("strain").values;
  const double end = e.empty() ? 0.0 : e.back();
  const auto& v = res.stats.verdict;
  if (v.quasi_static) return end;
  double last = 0.0;
  for (double x : e)
    if (x < v.lost_at_strain - 1e-12) last = x;
  return last;
}

// The comparison starts at 10 % of the specimen's range, where the specimens' quasi-static check
// starts (specimen.hpp, RunStats::kinetic_internal_max): the explicit run starts from rest with
// a smooth velocity ramp (fe::smooth_ramp) and, at fast loading, reaches the first percent of
// strain within a few wave transits, which is not quasi-static by design. The largest
// difference below it is reported (start-up column), not asserted.
constexpr double kStart = 0.10;

struct Outcome {
  Row row;
  std::string reference;
  double compared_to = 0.0;  // strain
  double valid_to = 0.0;     // strain where the calib run is quasi-static up to
  double ref_to = 0.0;       // strain the reference reaches
  double max_rel = 0.0, at = 0.0;
  double startup_rel = 0.0;  // largest difference below kStart of the range (not asserted)
  double tolerance = 0.0;
  double calib_seconds = 0.0, ref_seconds = 0.0;
  std::string note;
  bool pass = false;                       // within tolerance
  const char* expected_failure = nullptr;  // known_failures() entry of the row
  bool ok() const { return expected_failure ? !pass : pass; }
};

// Tolerances (pointwise, relative to the reference with the 2 %-of-peak floor):
//   closed form, static path: 0.5 %: the discrete homogeneous state is exact for the F-bar hex,
//     so what is left is the Newton tolerance and the output interpolation;
//   closed form, explicit: 2 %: inertia of a quasi-static run with KE/IE < 1 % and the
//     ring-down of the smooth ramp;
//   ccx, tension: 3 %: two element formulations (calib's F-bar hex, ccx C3D8I) on the paper's
//     mesh; the rubber-only tension_y agrees within 2 % of peak, the cords add the springs'
//     (exact) and the tie's interpolation;
//   ccx, compression: 5 %: bonded-edge compression is mesh-sensitive (tests/specimens: at 30 %
//     calib 2550 / 2378 / 2306 N and C3D8R 2317 / 2244 / 2192 N on 4x4x5 / 8x8x10 / 12x12x15
//     blocks converge toward each other, 6 % apart on the middle mesh).
double tolerance_of(const Row& r) {
  if (reference_of(r) == Reference::closed_form)
    return r.solver == sp::Solver::static_equilibrium ? 0.005 : 0.02;
  return compression(r.test) ? 0.05 : 0.03;
}

// verbose: every compared point on stderr.
Outcome evaluate(const Row& r, const CcxReference* ccx, bool verbose) {
  Outcome o;
  o.row = r;
  o.tolerance = tolerance_of(r);
  const md::MaterialSet m = material();
  const sp::Setup setup = setup_of(r);
  sp::Result res;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    res = sp::simulate(m, setup);
  } catch (const std::exception& e) {
    o.note = std::string("calib run failed: ") + e.what();
    return o;
  }
  o.calib_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Series cal = series_of(res.curve);
  o.valid_to = quasi_static_end(res);
  if (!res.stats.verdict.quasi_static)
    o.note = fmt::format("not quasi-static from {:.3f}: {}", res.stats.verdict.lost_at_strain,
                         sp::to_string(res.stats.verdict.reason));

  Series ref;
  if (reference_of(r) == Reference::closed_form) {
    o.reference = "closed form";
    ref = closed_form(m, setup.max_strain, 75);
    o.ref_to = setup.max_strain;
  } else {
    o.reference = compression(r.test) ? "ccx C3D8R" : "ccx C3D8I";
    if (!ccx || !ccx->error.empty()) {
      o.note = "ccx failed: " + (ccx ? ccx->error.substr(0, 200) : std::string("not run"));
      return o;
    }
    ref = ccx->curve;
    o.ref_to = ccx->final_strain;
    o.ref_seconds = ccx->wall_seconds;
    if (ccx->crossed)
      o.note += std::string(o.note.empty() ? "" : "; ") +
                "ccx reference ends where a free face crosses a bonded platen's plane";
  }
  o.compared_to = std::min(o.valid_to, o.ref_to);
  double peak = 0.0;
  for (std::size_t i = 0; i < ref.strain.size(); ++i)
    if (ref.strain[i] <= o.compared_to + 1e-12) peak = std::max(peak, std::abs(ref.stress[i]));
  const double floor = 0.02 * peak;
  int points = 0;
  for (std::size_t i = 0; i < ref.strain.size(); ++i) {
    const double e = ref.strain[i];
    if (e <= 0.0 || e > o.compared_to + 1e-12) continue;
    const double d =
        std::abs(interpolate(cal, e) - ref.stress[i]) / std::max(std::abs(ref.stress[i]), floor);
    if (e < kStart * setup.max_strain) {
      o.startup_rel = std::max(o.startup_rel, d);
      continue;
    }
    if (verbose)
      std::fprintf(stderr, "  strain %.4f ref %.5g calib %.5g rel %.3f %%\n", e, ref.stress[i],
                   interpolate(cal, e), 100 * d);
    ++points;
    if (d > o.max_rel) o.max_rel = d, o.at = e;
  }
  if (points < 5) {
    o.note = fmt::format("only {} reference points in the compared range", points);
    return o;
  }
  o.pass = o.max_rel <= o.tolerance;
  return o;
}

// Known failures: rows outside their tolerance on the current code, each with its measured
// figure and its cause. Such a row counts as an expected failure; the day it passes, the run
// fails ("expected to fail, passes") so that the entry is removed.
struct KnownFailure {
  sp::Test test;
  double friction;
  sp::CordPlacement cords;
  sp::Solver solver;
  const char* why;
};
const std::vector<KnownFailure>& known_failures() {
  static const std::vector<KnownFailure> k{
      // Measured 5.88 % at 30 % (fast), growing with strain like the prism's 4.78 %: the
      // coarse O-grid in bonded-edge compression, Coulomb walls against ccx's bonded faces.
      {sp::Test::compression_cylinder, 0.778, sp::CordPlacement::none,
       sp::Solver::explicit_dynamics,
       "coarse O-grid in bonded-edge compression: above ccx C3D8R by more than 5 % at 30 %"},
      // Measured 5.09 % (fast), 5.11 % (paper) and 5.11 % (static, stick walls: the same
      // boundary conditions as ccx's bonded faces) at 29.2 %; without cords 4.78-4.80 %, with
      // embedded cords 4.87-4.91 %. The static row shows it is the elements (F-bar hex against
      // C3D8R on the paper's coarse prism in bonded-edge compression), not the friction.
      {sp::Test::compression_prism, 0.778, sp::CordPlacement::shared_node,
       sp::Solver::explicit_dynamics,
       "F-bar hex vs C3D8R on the coarse prism in bonded-edge compression: 5.1 % at 29 %"},
      {sp::Test::compression_prism, 0.778, sp::CordPlacement::shared_node,
       sp::Solver::static_equilibrium,
       "F-bar hex vs C3D8R on the coarse prism in bonded-edge compression: 5.1 % at 29 %"},
  };
  return k;
}
const KnownFailure* known_failure(const Row& r) {
  for (const auto& k : known_failures())
    if (k.test == r.test && k.friction == r.friction && k.cords == r.cords && k.solver == r.solver)
      return &k;
  return nullptr;
}

std::vector<Row> rows_of(sp::Test t) {
  std::vector<Row> rows;
  const std::vector<double> frictions =
      compression(t) ? std::vector<double>{0.0, 0.778} : std::vector<double>{0.778};
  std::vector<sp::CordPlacement> cords{sp::CordPlacement::none, sp::CordPlacement::shared_node,
                                       sp::CordPlacement::embedded};
  if (t == sp::Test::compression_cylinder)
    cords = {sp::CordPlacement::none};  // the O-grid has no cord layers
  for (double f : frictions)
    for (auto c : cords) {
      for (auto l : {Loading::fast, Loading::paper})
        rows.push_back({t, f, c, l, sp::Solver::explicit_dynamics});
      if (t != sp::Test::compression_cylinder)
        rows.push_back({t, f, c, Loading::fast, sp::Solver::static_equilibrium});
    }
  return rows;
}

// The default suite's subset: every specimen and both frictions, at fast loading.
std::vector<Row> default_rows() {
  using sp::CordPlacement;
  using sp::Test;
  const auto ex = sp::Solver::explicit_dynamics;
  // tension_x rubber only: ccx's Newton on the shared-node deck's tension-only springs needs
  // 3-4x the increments (the whole matrix and the default suite's shared-node deck test cover it).
  return {{Test::tension_x, 0.778, CordPlacement::none, Loading::fast, ex},
          {Test::tension_y, 0.778, CordPlacement::none, Loading::fast, ex},
          {Test::compression_prism, 0.0, CordPlacement::none, Loading::fast, ex},
          {Test::compression_prism, 0.778, CordPlacement::none, Loading::fast, ex},
          {Test::compression_cylinder, 0.0, CordPlacement::none, Loading::fast, ex},
          {Test::compression_cylinder, 0.778, CordPlacement::none, Loading::fast, ex}};
}

std::string result_of(const Outcome& o) {
  if (o.expected_failure)
    return o.pass ? "FAIL: expected to fail, passes"
                  : std::string("expected failure: ") + o.expected_failure;
  return o.pass ? "pass" : "FAIL";
}

std::string table(const std::vector<Outcome>& out) {
  std::string s =
      "| specimen | friction | cords | loading | solver | reference | calib valid to | reference "
      "to | compared to | "
      "max rel. diff | at strain | tolerance | result | start-up diff | calib s | ref s |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& o : out) {
    const auto& r = o.row;
    const std::string friction =
        compression(r.test) ? fmt::format("{}", r.friction) : std::string("-");
    s += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.2f} % | {:.3f} | {:.1f} % | "
        "{} | {:.2f} % | {:.1f} | {:.1f} |\n",
        sp::to_string(r.test), friction, sp::to_string(r.cords), name(r.loading), name(r.solver),
        o.reference, o.valid_to, o.ref_to, o.compared_to, 100 * o.max_rel, o.at, 100 * o.tolerance,
        result_of(o) + (o.note.empty() ? std::string() : "; " + o.note), 100 * o.startup_rel,
        o.calib_seconds, o.ref_seconds);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<sp::Test> tests;
  std::string subset = "all", out_file;
  int ccx_threads = 1;
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--specimen")
      tests.push_back(sp::test_from_string(next()));
    else if (a == "--subset")
      subset = next();
    else if (a == "--out")
      out_file = next();
    else if (a == "--ccx-threads")
      ccx_threads = std::stoi(next());
    else if (a == "--verbose")
      verbose = true;
    else {
      std::fprintf(stderr,
                   "usage: verify_matrix [--specimen NAME]... [--subset default|all] [--out "
                   "FILE.md] [--ccx-threads N] [--verbose]\n");
      return 2;
    }
  }
  if (subset != "all" && subset != "default") {
    std::fprintf(stderr, "verify_matrix: --subset is default or all, not '%s'\n", subset.c_str());
    return 2;
  }
  if (tests.empty())
    tests = {sp::Test::tension_x, sp::Test::tension_y, sp::Test::compression_prism,
             sp::Test::compression_cylinder};

  std::vector<Row> rows;
  if (subset == "default") {
    for (const Row& r : default_rows())
      if (std::find(tests.begin(), tests.end(), r.test) != tests.end()) rows.push_back(r);
  } else {
    for (sp::Test t : tests)
      for (const Row& r : rows_of(t)) rows.push_back(r);
  }

  const auto exe = cx::find_ccx();
  // One ccx run per (specimen, friction, cords): the reference does not depend on the loading
  // speed or on calib's solver.
  std::map<std::tuple<int, double, int>, CcxReference> refs;
  std::vector<Outcome> out;
  bool all_pass = true;
  for (const Row& r : rows) {
    const CcxReference* ref = nullptr;
    if (reference_of(r) == Reference::ccx) {
      if (!exe) {
        std::fprintf(stderr, "verify_matrix: ccx not found (apt-get install calculix-ccx)\n");
        return 1;
      }
      const auto key = std::make_tuple(int(r.test), r.friction, int(r.cords));
      auto it = refs.find(key);
      if (it == refs.end()) {
        sp::Setup s = setup_of(r);
        s.solver = sp::Solver::explicit_dynamics;
        it = refs.emplace(key, run_ccx(material(), s, *exe, ccx_threads,
                                       subset == "default" ? 0.05 : 0.01))
                 .first;
      }
      ref = &it->second;
    }
    out.push_back(evaluate(r, ref, verbose));
    Outcome& o = out.back();
    if (const KnownFailure* k = known_failure(r)) o.expected_failure = k->why;
    all_pass = all_pass && o.ok();
    std::fprintf(
        stderr,
        "%s friction %.3f cords %s %s %s: %s %.2f %% at %.3f (to %.3f; tol %.1f %%) %s %s\n",
        sp::to_string(r.test), r.friction, sp::to_string(r.cords), name(r.loading), name(r.solver),
        o.reference.c_str(), 100 * o.max_rel, o.at, o.compared_to, 100 * o.tolerance,
        result_of(o).c_str(), o.note.c_str());
  }
  const std::string t = table(out);
  std::fputs(t.c_str(), stdout);
  if (!out_file.empty()) calib::io::write_file_atomically(out_file, t);
  return all_pass ? 0 : 1;
}
