// The runnable specimen decks (specimens/decks.hpp), checked two ways:
//   * the CalculiX deck exactly as `calib export-deck` writes it, run by ccx, against calib's own
//     virtual test (specimens::simulate) on the same mesh: the independent peer solver
//     reproduces the curve (issue 6/7 Done-when: tension_y within 2 % of peak). Not a test
//     (measured, left for later): tension_x, where the cords carry the load, differs by 2.4 % of
//     peak at 15 % strain, and ccx's Newton stalls there at 18.6-30.5 % strain (path-dependent)
//     with the tension-only cords but converges with cords linear in compression too;
//   * the LS-DYNA deck read back field by field: the material block is calib/io's cards, the
//     mesh is build()'s, the loading curve is the specimen's prescribed motion.
#include "calculix_harness.hpp"

#include "calib/io/cards.hpp"
#include "specimens/decks.hpp"

#include <map>
#include <sstream>

using namespace calib;
namespace sp = calib::specimens;
namespace cx = calib::specimens::calculix;

namespace {

struct Diff {
  double max_of_peak = 0.0, at = 0.0, peak = 0.0;
  int points = 0;
};

// max over the ccx increments of |calib(strain) - ccx(strain)| / calib's peak stress.
Diff compare(const sp::Curve& own, const sp::Curve& ccx) {
  Diff d;
  for (double s : own.column("stress").values) d.peak = std::max(d.peak, std::abs(s));
  const auto& e = ccx.column("strain").values;
  const auto& s = ccx.column("stress").values;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double diff = std::abs(own.interpolate("strain", "stress", e[i]) - s[i]) / d.peak;
    ++d.points;
    if (diff > d.max_of_peak) d.max_of_peak = diff, d.at = e[i];
  }
  return d;
}

struct CcxRun {
  sp::Curve ccx, own;
  Diff diff;
  double ccx_seconds = 0.0, final_time = 0.0;
  std::size_t springs = 0, ties = 0;
};

CcxRun run_both(const models::MaterialSet& m, const sp::Setup& s, const char* label) {
  const cx::Deck deck = sp::calculix_specimen_deck(m, s);
  const auto exe = cx::find_ccx();
  REQUIRE(exe);
  const cx::RunResult r = cx::run(deck, {.ccx = *exe, .threads = 2});
  CcxRun out;
  out.ccx = sp::curve_from_calculix(r, m, s);
  out.own = sp::simulate(m, s).curve;
  out.diff = compare(out.own, out.ccx);
  out.ccx_seconds = r.wall_seconds;
  out.final_time = r.final_time;
  for (const auto& g : deck.springs) out.springs += g.ends.size();
  out.ties = deck.ties.size();
  std::printf("%s: exported CalculiX deck (%zu hexes %s, %zu SPRINGA cords in %zu groups, %zu tied nodes) vs calib: "
              "max |d sigma| = %.3f %% of peak %.4f MPa at strain %.3f (%d increments, ccx %.1f s)\n",
              label, deck.hexes.size(), std::string(cx::to_string(deck.element)).c_str(), out.springs, deck.springs.size(),
              out.ties, 100 * out.diff.max_of_peak, out.diff.peak, out.diff.at, out.diff.points, out.ccx_seconds);
  return out;
}

}  // namespace

TEST_CASE("calculix_specimen_deck: cords become tension-only SPRINGA groups, embedded nodes *EQUATION ties",
          "[calculix][decks]") {
  const models::MaterialSet m;  // Table 1
  sp::Setup s = sp::Setup::fast(sp::Test::tension_x);
  const sp::Built b = sp::build(m, s);
  const cx::Deck d = sp::calculix_specimen_deck(m, s);
  std::size_t springs = 0;
  for (const auto& g : d.springs) {
    springs += g.ends.size();
    CHECK(g.tension_only);
    // K = E CA / L0 of every cable in the group (formulations.md 3.1).
    for (const auto& e : g.ends) {
      const auto& X = b.model.nodes().X;
      const double L0 = std::hypot(X[0][e[1]] - X[0][e[0]], X[1][e[1]] - X[1][e[0]], X[2][e[1]] - X[2][e[0]]);
      CHECK(g.stiffness == Approx(m.cord_E * m.cord_area / L0).epsilon(1e-10));
    }
  }
  CHECK(springs == b.cords->size());
  CHECK(d.ties.empty());
  const std::string text = cx::deck_text(d);
  CHECK(text.find("*ELEMENT, TYPE=SPRINGA, ELSET=CORD1") != std::string::npos);
  CHECK(text.find("*SPRING, ELSET=CORD1, NONLINEAR\n\n0., -1000.\n0., 0.\n") != std::string::npos);

  s.cords = sp::CordPlacement::embedded;
  const sp::Built be = sp::build(m, s);
  const cx::Deck de = sp::calculix_specimen_deck(m, s);
  CHECK(de.ties.size() == be.cord_nodes.size());
  for (const auto& t : de.ties) {
    // The tie reproduces the embedded node's reference position from its hosts' (exact for
    // the trilinear map): sum w X_host = X_node.
    for (int c = 0; c < 3; ++c) {
      double x = 0.0;
      for (const auto& [n, w] : t.terms) x += w * be.model.nodes().X[c][n];
      CHECK(x == Approx(be.model.nodes().X[c][t.node]).margin(1e-9));
    }
  }
  CHECK(cx::deck_text(de).find("*EQUATION\n9\n") != std::string::npos);
  // Impacts are explicit dynamics: no CalculiX deck.
  CHECK_THROWS_AS(sp::calculix_specimen_deck(m, sp::Setup::fast(sp::Test::drop_hammer)), cx::DeckError);
}

TEST_CASE("exported CalculiX tension_y deck (Table 1, shared-node cords) run by ccx: calib's curve within 2 % of peak to 110 %",
          "[calculix][decks][long]") {
  if (!calib::test::ccx::ccx_or_skip()) return;
  const models::MaterialSet m;  // Table 1: A1 0.5, A2 4.2, nu 0.495, E 250, CA 3 (MAT_027 form in calib)
  const sp::Setup s = sp::Setup::fast(sp::Test::tension_y);
  const CcxRun r = run_both(m, s, "tension_y");
  CHECK(r.final_time == Approx(1.0));
  CHECK(r.ccx.column("strain").values.back() == Approx(1.10));
  CHECK(r.springs > 0);
  CHECK(r.diff.points >= 20);
  CHECK(r.diff.max_of_peak < 0.02);
}

TEST_CASE("lsdyna_specimen_deck: material cards of calib/io, build()'s mesh, the specimen's motion, fields in 80 columns",
          "[decks]") {
  const models::MaterialSet m;
  for (sp::Test t : {sp::Test::tension_x, sp::Test::tension_y, sp::Test::compression_prism, sp::Test::compression_cylinder,
                     sp::Test::drop_hammer, sp::Test::gas_gun}) {
    INFO(sp::to_string(t));
    const sp::Setup s = sp::Setup::fast(t);
    const sp::Built b = sp::build(m, s);
    const std::string deck = sp::lsdyna_specimen_deck(m, s);
    // Material block: exactly calib/io's cards, and they read back to the material.
    const auto model_start = deck.find("*TITLE");
    REQUIRE(model_start != std::string::npos);
    const io::LsDynaDeck cards = io::parse_lsdyna_keyword(deck.substr(0, model_start) + "*END\n", "deck");
    REQUIRE(cards.rubber);
    CHECK(cards.rubber->a == Approx(m.A1).epsilon(1e-7));
    CHECK(cards.rubber->b == Approx(m.A2).epsilon(1e-7));
    CHECK(cards.rubber->ro == Approx(b.reduced_density).epsilon(1e-5));
    CHECK(bool(cards.cord) == (b.cords != nullptr));

    // Keyword blocks and their data lines.
    std::map<std::string, std::vector<std::string>> blocks;
    std::istringstream in(deck);
    std::string line, current;
    std::size_t longest = 0;
    while (std::getline(in, line)) {
      longest = std::max(longest, line.size());
      if (line.empty() || line[0] == '$') continue;
      if (line[0] == '*') {
        current = line.substr(1);
        blocks[current];
        continue;
      }
      blocks[current].push_back(line);
    }
    CHECK(longest <= 80);
    CHECK(deck.rfind("*END\n") == deck.size() - 5);
    // *NODE: I8 + 3 E16; the specimen's nodes first, exactly (16 columns keep ~1e-12 here).
    const auto& node_lines = blocks["NODE"];
    const bool platens = !sp::is_tension(t);
    CHECK(node_lines.size() == b.model.nodes().size() + (platens ? 8u : 0u));
    const auto& X = b.model.nodes().X;
    double worst = 0.0;
    for (std::size_t i = 0; i < b.model.nodes().size(); ++i) {
      const std::string& l = node_lines[i];
      REQUIRE(std::stol(l.substr(0, 8)) == long(i) + 1);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(std::stod(l.substr(8 + 16 * c, 16)) - X[c][i]));
    }
    CHECK(worst < 1e-9);
    CHECK(blocks["ELEMENT_SOLID"].size() == b.rubber->size());
    CHECK(blocks["ELEMENT_BEAM"].size() == (b.cords ? b.cords->size() : 0u));
    if (!sp::is_impact(t)) {
      // The last *DEFINE_CURVE point is the prescribed displacement at the end of the test.
      const auto& pts = blocks["DEFINE_CURVE"];
      REQUIRE(pts.size() >= 2);
      const std::string& last = pts.back();
      CHECK(std::stod(last.substr(0, 20)) == Approx(b.t_end).epsilon(1e-7));
      CHECK(std::stod(last.substr(20, 20)) == Approx(b.prescribed_displacement(b.t_end)).epsilon(1e-7));
    } else {
      CHECK(blocks.count("INITIAL_VELOCITY_GENERATION") == 1);
    }
    CHECK(blocks.count(sp::is_tension(t) ? "BOUNDARY_PRESCRIBED_MOTION_SET" : "CONTACT_AUTOMATIC_NODES_TO_SURFACE") == 1);
  }
  sp::Setup e = sp::Setup::fast(sp::Test::tension_x);
  e.cords = sp::CordPlacement::embedded;
  CHECK_THROWS_AS(sp::lsdyna_specimen_deck(m, e), cx::DeckError);
}
