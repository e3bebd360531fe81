// make_peer_curves: the peer-solver identification data of experiments/peer_calculix/. Each
// case is a material of known constants and a few of calib's laboratory tests (specimens/
// specimen.hpp meshes) solved by CalculiX ccx 2.20 instead of by calib; each curve is written
// as <case>/<test>.csv with its calib/io/csv.hpp metadata <test>.csv.json and the exact ccx
// input <test>.inp it came from. `calib fit fits/peer_<case>.json` then has to find the
// constants from another solver's curves (tests/fit/peer_calculix_test.cpp). Run it through
// scripts/make-peer-curves, which builds it; experiments/peer_calculix/README.md says what
// each case is.
//
// The decks:
//   tension_x / tension_y: specimens::calculix_specimen_deck() (decks/decks.hpp), i.e. what
//     `calib export-deck <test> --format calculix` writes: the specimen's mesh, grips moved
//     +-U/2 along the load with the lateral DOFs held, shared-node cords as tension-only
//     SPRINGA springs; the element chosen per case; the strain read by curve_from_calculix().
//   compression_prism, frictionless (lubricated platens): the prism's bottom face held in z,
//     its top face moved down by max_strain * H, x and y free on both faces -- a frictionless
//     flat rigid platen exactly, as long as no side face reaches a platen (the deformation is
//     then homogeneous, which ccx's static path keeps). Three DOFs of two bottom corner nodes
//     (x, y of the origin corner, y of its x neighbour) remove the rigid motions in the platen
//     plane that frictionless platens leave free; the homogeneous state satisfies them with
//     zero reaction.
//   compression_prism, frictional: two rigid C3D8 platens in node-to-surface penalty contact
//     with Coulomb friction (decks/calculix.hpp Platen, Contact) with every exterior face
//     of the prism as slave, the settings of tests/decks/calculix_specimens_test.cpp's
//     frictional prism (penalty 1e5 N/mm^3, stick slope 1e4 N/mm^3, platens 10 mm wider than
//     the prism); the platen force is the stress.
// No noise is added: the curves are noise-free peer-solver results (the "noise" field says so).
//
// Usage: make_peer_curves [--out DIR] [--ccx PATH] [CASE ...]     (default: every case)
#include "calib/io/atomic_file.hpp"
#include "models/material_set.hpp"
#include "decks/calculix.hpp"
#include "specimens/curve_text.hpp"
#include "decks/decks.hpp"
#include "specimens/specimen.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace sp = calib::specimens;
namespace cx = calib::specimens::calculix;
using calib::models::MaterialSet;

struct PeerCurve {
  sp::Test test;
  double max_strain = 0.0;
  double friction = 0.0;  // compression only
  cx::Element element = cx::Element::C3D8R;
  double lateral = 0.0;  // compression only: prism side (mm) if not the specimen's 22.16
};

struct PeerCase {
  std::string name, what;
  MaterialSet material;
  sp::CordPlacement cords = sp::CordPlacement::none;
  std::vector<PeerCurve> curves;
};

// The constants of the identification cases: chosen, not [KM07] Table 1 (C10 0.5, C01 4.2,
// cord area 3 mm^2), so that a fit that merely stays at Table 1 fails.
MaterialSet peer_material(double C10, double C01, double cord_area = 3.0) {
  MaterialSet m;
  m.form = calib::models::RubberForm::split;
  m.A1 = C10, m.A2 = C01, m.nu = 0.495;
  m.cord_E = 250.0, m.cord_area = cord_area;
  return m;
}

std::vector<PeerCase> peer_cases() {
  using sp::Test;
  using E = cx::Element;
  return {
      {"rubber_tc",
       "rubber only: tension_y to 100 % and the prism between frictionless platens to 40 %",
       peer_material(1.2, 2.5),
       sp::CordPlacement::none,
       {{Test::tension_y, 1.00, 0.0, E::C3D8R}, {Test::compression_prism, 0.40, 0.0, E::C3D8R}}},
      {"cords_tension",
       "rubber + shared-node cords (E 250 MPa, area 2 mm^2): tension_x to 40 %, tension_y to 100 %",
       peer_material(1.2, 2.5, 2.0),
       sp::CordPlacement::shared_node,
       {{Test::tension_x, 0.40, 0.0, E::C3D8R}, {Test::tension_y, 1.00, 0.0, E::C3D8R}}},
      // Its tension_y curve is rubber_tc's (the same deck): fits/peer_friction_prism.json reads
      // that one.
      {"friction_prism",
       "rubber only: the prism between platens with friction 0.778 ([KM07] section 5) to 60 %",
       peer_material(1.2, 2.5),
       sp::CordPlacement::none,
       {{Test::compression_prism, 0.60, 0.778, E::C3D8R}}},
      {"user_report",
       "rubber only, the reported case: tension_y to 100 %, 22.15 x 22.15 x 18 prism between "
       "frictionless "
       "platens to 70 %",
       peer_material(0.8, 3.1),
       sp::CordPlacement::none,
       {{Test::tension_y, 1.00, 0.0, E::C3D8R},
        {Test::compression_prism, 0.70, 0.0, E::C3D8R, 22.15}}},
  };
}

sp::Setup setup_of(const PeerCase& c, const PeerCurve& k) {
  sp::Setup s = sp::Setup::fast(k.test);
  s.cords = c.cords;
  s.max_strain = k.max_strain;
  if (!sp::is_tension(k.test)) {
    s.friction = k.friction;
    if (k.lateral > 0.0) s.lx = s.ly = k.lateral;
  }
  return s;
}

// Output every 1 % of the step (100 increments to max_strain): ~100 points a curve.
constexpr double kIncrement = 0.01;

cx::Deck peer_deck(const PeerCase& c, const PeerCurve& k, const sp::Setup& s) {
  const MaterialSet& m = c.material;
  sp::CalculixDeckOptions o;
  o.element = k.element;
  o.increment = kIncrement;
  if (sp::is_tension(k.test)) return sp::calculix_specimen_deck(m, s, o);

  const sp::Built b = sp::build(m, s);
  cx::Deck d = sp::calculix_specimen_deck(m, s, o);  // mesh, law, sets LOAD/SUPPORT, increments
  d.heading = fmt::format(
      "calib {} specimen between {} platens (mu {}), C10 {} C01 {} nu {} (split Mooney-Rivlin)",
      sp::to_string(k.test), k.friction > 0 ? "frictional" : "frictionless", k.friction, m.A1, m.A2,
      m.nu);
  d.fixed.clear();
  d.prescribed.clear();
  const double travel = s.max_strain * b.gauge_length;
  if (k.friction == 0.0) {
    // Two corner nodes of the bottom face: the origin corner (x, y held) and its neighbour
    // along x (y held) -- the rigid motions in the platen plane.
    const auto& X = b.model.nodes().X;
    std::optional<calib::fe::Index> origin, along_x;
    double x_far = -1.0;
    for (calib::fe::Index n : b.support_nodes) {
      if (X[0][n] == 0.0 && X[1][n] == 0.0) origin = n;
      if (X[1][n] == 0.0 && X[0][n] > x_far) x_far = X[0][n], along_x = n;
    }
    if (!origin || !along_x) throw std::logic_error("prism: no bottom corner nodes at y = 0");
    d.node_sets.push_back({"CORNER0", {*origin}});
    d.node_sets.push_back({"CORNERX", {*along_x}});
    d.fixed = {{"SUPPORT", 3, 3}, {"CORNER0", 1, 2}, {"CORNERX", 2, 2}};
    d.prescribed = {{"LOAD", 3, -travel}};
    d.reaction_output = {"LOAD", "SUPPORT"};
    return d;
  }
  // Frictional platens; named LOAD (top, moved) and SUPPORT so that curve_from_calculix reads
  // the platen force.
  d.node_sets.clear();
  const double margin = 10.0;
  cx::Platen bottom{.name = "SUPPORT",
                    .z = 0.0,
                    .facing = +1,
                    .x0 = -margin,
                    .x1 = s.lx + margin,
                    .y0 = -margin,
                    .y1 = s.ly + margin};
  cx::Platen top = bottom;
  top.name = "LOAD", top.z = s.lz, top.facing = -1, top.displacement = -travel;
  d.platens = {bottom, top};
  d.contact =
      cx::Contact{.penalty = 1e5, .tension = 1e-2, .friction = k.friction, .stick_slope = 1e4};
  d.reaction_output = {"LOAD", "SUPPORT"};
  return d;
}

// The specimen as ccx saw it: geometry, mesh, cords, loading range, friction; the explicit
// solver's controls of setup_json (speed, time step, ramp) do not apply to a static ccx run.
nlohmann::json specimen_json(const sp::Setup& s) {
  nlohmann::json j = sp::setup_json(s);
  for (const char* k : {"speed_m_per_s", "ramp_time_ms", "solver", "tssfac", "step_estimate",
                        "mass_damping_per_ms"})
    j.erase(k);
  if (s.cords == sp::CordPlacement::none)
    for (const char* k :
         {"cord_layers", "cord_k", "cord_stride", "cord_cut_length_mm", "specimen_angle_deg"})
      j.erase(k);
  if (sp::is_tension(s.test)) j.erase("friction");
  return j;
}

int run_case(const PeerCase& c, const fs::path& out, const fs::path& ccx,
             const std::string& command) {
  const MaterialSet& m = c.material;
  const auto law = calib::models::MooneyRivlinSplit<double>::from_nu(m.A1, m.A2, m.nu);
  for (const PeerCurve& k : c.curves) {
    const sp::Setup s = setup_of(c, k);
    const cx::Deck deck = peer_deck(c, k, s);
    const std::string stem = sp::to_string(k.test);
    const fs::path dir = out / c.name;
    const std::string element(cx::to_string(k.element));
    std::fprintf(stderr, "make_peer_curves: %s/%s (ccx %s, %zu hexes) ...\n", c.name.c_str(),
                 stem.c_str(), element.c_str(), deck.hexes.size());
    // One thread: ccx's result does not then depend on the machine's thread count.
    const cx::RunResult r = cx::run(
        deck, {.ccx = ccx, .threads = 1, .timeout_seconds = 3600.0, .accept_incomplete = true});
    const sp::Curve curve = sp::curve_from_calculix(r, m, s);
    const double reached = s.max_strain * r.final_time;
    std::fprintf(stderr, "  ccx %.1f s, %zu increments, strain %.4f of %.2f (%s)\n", r.wall_seconds,
                 curve.size() - 1, reached, s.max_strain,
                 r.completed ? "completed" : "stopped early");

    const std::string deck_name = stem + ".inp";
    const std::vector<std::string> cols{"strain", "stress", "force"};
    const bool compression = !sp::is_tension(k.test);
    std::string boundary;
    if (!compression)
      boundary = "grip faces moved +-U/2 along the load, lateral DOFs held (clamped)";
    else if (k.friction == 0.0)
      boundary =
          "frictionless platens: bottom face held in z, top face moved down, x and y free (two "
          "corner nodes hold "
          "the in-plane rigid motions)";
    else
      boundary = fmt::format(
          "rigid C3D8 platens, node-to-surface penalty contact (1e5 N/mm^3) with Coulomb friction "
          "{} "
          "(stick slope 1e4 N/mm^3)",
          k.friction);
    const std::string provenance = fmt::format(
        "PEER-SOLVER SYNTHETIC: generated by CalculiX 2.20 {} from {} (calib's {} mesh, {}), "
        "constants C10 {} MPa, "
        "C01 {} MPa, nu {} (split Mooney-Rivlin, D1 {:.6g} 1/MPa){}; no noise added; not a "
        "measurement",
        element, deck_name, stem, boundary, m.A1, m.A2, m.nu, law.D1,
        c.cords == sp::CordPlacement::none
            ? std::string(", rubber only")
            : fmt::format(", shared-node cords E {} MPa, area {} mm^2 as tension-only "
                          "SPRINGA springs",
                          m.cord_E, m.cord_area));
    nlohmann::json params{{"form", "split"}, {"A1", m.A1}, {"A2", m.A2},          {"C10", m.A1},
                          {"C01", m.A2},     {"nu", m.nu}, {"D1_per_MPa", law.D1}};
    if (c.cords != sp::CordPlacement::none)
      params["cord_E"] = m.cord_E, params["cord_area"] = m.cord_area;
    nlohmann::json meta{
        {"columns", sp::curve_columns_json(curve, cols)},
        {"specimen", specimen_json(s)},
        {"mode", compression ? "uniaxial_compression" : "uniaxial_tension"},
        {"synthetic", true},
        {"measured", false},
        {"peer_solver",
         {{"name", "CalculiX ccx"},
          {"version", "2.20"},
          {"element", element},
          {"deck", deck_name},
          {"analysis", "*STATIC, NLGEOM; one step, step time 0..1 = strain 0..max_strain"},
          {"boundary", boundary},
          {"increment", kIncrement}}},
        {"provenance", provenance},
        {"case", c.name},
        {"case_description", c.what},
        {"generated_by", command},
        {"noise",
         {{"kind", "none"},
          {"note",
           "noise-free; the misfit a fit sees is calib's model of the test against ccx's"}}},
        {"parameters", params},
        {"run",
         {{"increments", curve.size() - 1},
          {"final_strain", reached},
          {"completed", r.completed},
          {"hexes", deck.hexes.size()},
          {"nodes", deck.coordinates.size()}}}};
    if (c.cords != sp::CordPlacement::none) {
      std::size_t springs = 0;
      for (const auto& g : deck.springs) springs += g.ends.size();
      meta["run"]["springs"] = springs;
    }
    // Nothing is written unless every file's text is ready.
    const std::string csv_text = sp::curve_csv(curve, cols), deck_text = cx::deck_text(deck),
                      meta_text = meta.dump(2) + "\n";
    calib::io::write_file_atomically(dir / deck_name, deck_text);
    calib::io::write_file_atomically(dir / (stem + ".csv"), csv_text);
    calib::io::write_file_atomically(dir / (stem + ".csv.json"), meta_text);
    std::fprintf(stderr, "  wrote %s/%s.{inp,csv,csv.json}\n", (out / c.name).string().c_str(),
                 stem.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path out = "experiments/peer_calculix";
  std::optional<fs::path> ccx;
  std::vector<std::string> wanted;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--ccx" && i + 1 < argc)
      ccx = fs::path(argv[++i]);
    else if (a == "-h" || a == "--help") {
      std::printf("usage: make_peer_curves [--out DIR] [--ccx PATH] [CASE ...]\ncases:");
      for (const auto& c : peer_cases()) std::printf(" %s", c.name.c_str());
      std::printf("\n");
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "make_peer_curves: unknown option %s\n", a.c_str());
      return 2;
    } else
      wanted.push_back(a);
  }
  if (!ccx) ccx = cx::find_ccx();
  if (!ccx) {
    std::fprintf(stderr,
                 "make_peer_curves: ccx not found (apt-get install calculix-ccx, or --ccx PATH / "
                 "CALIB_CCX)\n");
    return 2;
  }
  std::vector<PeerCase> cases;
  for (const auto& c : peer_cases())
    if (wanted.empty() || std::find(wanted.begin(), wanted.end(), c.name) != wanted.end())
      cases.push_back(c);
  if (cases.size() != (wanted.empty() ? peer_cases().size() : wanted.size())) {
    std::fprintf(stderr,
                 "make_peer_curves: unknown case among the arguments (--help lists them)\n");
    return 2;
  }
  try {
    for (const auto& c : cases) run_case(c, out, *ccx, "scripts/make-peer-curves " + c.name);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_peer_curves: %s\n", e.what());
    return 1;
  }
  return 0;
}
