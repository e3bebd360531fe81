// Embedded cords in ccx (SPRINGA springs whose end nodes are tied to their host hexes by
// *EQUATION, calculix.hpp SpringGroup / LinearTie) against the closed form of a homogeneous
// deformation: every hex node is moved by u = (F - I) X, so the embedded cord nodes, tied by the
// trilinear weights (exact for an affine field), follow x = F X too and every cord segment has
// the stretch lambda_c = |F a0| of its reference direction a0. The SPRINGA law
// F = k (L - L0), k = E CA / L0 (manual "Two-node 3-dimensional spring (SPRINGA)") then gives
// each segment the force E CA (lambda_c - 1) along F a0 / lambda_c, and the force the grip face
// at the cord's far end must carry beyond the rubber's is that vector. The rubber's part is the
// same deck without cords: the hex nodes' motion is prescribed, so it is identical.
//
// Two hexes (2 x 1 x 1 mm), a cord at 22 deg in the mid-plane z = 0.5 from the xmin face to the
// xmax face in four segments (one node on the shared face between the hexes, two on the
// gripped faces), F with stretch, contraction and shear (lambda_c = 1.30 at the end of the step).
#include "calculix_harness.hpp"

#include "calib/fe/embedded.hpp"
#include "calib/fe/mesh.hpp"

#include <numbers>

using namespace calib;
namespace cx = calib::specimens::calculix;

namespace {

constexpr double kE = 250.0, kCA = 2.6, kAngle = 22.0 * std::numbers::pi / 180.0;
// Deformation gradient at the end of the step (row-major); the step ramps u linearly in time.
constexpr std::array<std::array<double, 3>, 3> kF{
    {{1.3, 0.15, 0.0}, {0.0, 0.85, 0.0}, {0.0, 0.0, 0.95}}};

struct TwoHexCord {
  fe::Nodes nodes;
  fe::Block blk;
  std::vector<fe::Index> cord;  // cord nodes, xmin end first
};

TwoHexCord two_hex_cord() {
  TwoHexCord m;
  m.blk = fe::add_block(m.nodes, {.nx = 2, .ny = 1, .nz = 1, .lx = 2.0, .ly = 1.0, .lz = 1.0});
  const double y0 = 0.1, c = std::cos(kAngle), s = std::sin(kAngle);
  for (int k = 0; k <= 4; ++k) {
    const double x = 0.5 * k;
    m.cord.push_back(m.nodes.add(x, y0 + x * s / c, 0.5));
  }
  return m;
}

// F(t) = I + t (F - I): the deformation at step time t of the linear ramp.
std::array<std::array<double, 3>, 3> F_at(double t) {
  std::array<std::array<double, 3>, 3> F{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      F[i][j] = (i == j ? 1.0 : 0.0) + t * (kF[i][j] - (i == j ? 1.0 : 0.0));
  return F;
}

// The closed form: E CA (lambda_c - 1) F a0 / lambda_c, the force on the cord's xmax end.
std::array<double, 3> cord_force(double t) {
  const auto F = F_at(t);
  const std::array<double, 3> a0{std::cos(kAngle), std::sin(kAngle), 0.0};
  std::array<double, 3> a{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i] += F[i][j] * a0[j];
  const double lam = std::hypot(a[0], a[1], a[2]);
  const double N = kE * kCA * (lam - 1.0);
  return {N * a[0] / lam, N * a[1] / lam, N * a[2] / lam};
}

cx::Deck deck(const TwoHexCord& m, bool with_cord) {
  cx::Deck d;
  d.coordinates = cx::coordinates_of(m.nodes);
  d.hexes = m.blk.hexes;
  d.element = cx::Element::C3D8I;
  d.law = models::MooneyRivlinSplit<double>::from_nu(0.6, 3.9, 0.495);
  if (with_cord) {
    cx::SpringGroup g;
    g.elset = "CORD";
    for (std::size_t k = 0; k + 1 < m.cord.size(); ++k)
      g.ends.push_back({m.cord[k], m.cord[k + 1]});
    const double L0 = 0.5 / std::cos(kAngle);
    g.stiffness = kE * kCA / L0;
    d.springs = {g};
    const std::vector<fe::Index> conn = [&] {
      std::vector<fe::Index> c;
      for (const auto& h : m.blk.hexes) c.insert(c.end(), h.begin(), h.end());
      return c;
    }();
    const fe::EmbeddedCords tie(m.nodes, conn, m.cord);
    for (std::size_t b = 0; b < tie.size(); ++b) {
      cx::LinearTie t{tie.node(b), {}};
      for (int i = 0; i < 8; ++i) t.terms.emplace_back(tie.host_nodes(b)[i], tie.weights(b)[i]);
      d.ties.push_back(t);
    }
  }
  // Every hex node: one set each, its three DOFs prescribed to (F - I) X.
  const auto n_hex = static_cast<fe::Index>(d.coordinates.size() - m.cord.size());
  for (fe::Index n = 0; n < n_hex; ++n) {
    const std::string name = "N" + std::to_string(n + 1);
    d.node_sets.push_back({name, {n}});
    for (int i = 0; i < 3; ++i) {
      double u = 0.0;
      for (int j = 0; j < 3; ++j) u += (kF[i][j] - (i == j ? 1.0 : 0.0)) * m.nodes.X[j][n];
      d.prescribed.push_back({name, i + 1, u});
    }
  }
  d.node_sets.push_back({"XMAX", m.blk.face(fe::Face::xmax)});
  d.node_sets.push_back({"XMIN", m.blk.face(fe::Face::xmin)});
  d.reaction_output = {"XMAX", "XMIN"};
  d.increments.initial = d.increments.maximum = 0.25;
  return d;
}

}  // namespace

TEST_CASE(
    "ccx: an embedded cord under homogeneous deformation loads the grip with E CA (lambda - 1) F "
    "a0 / lambda",
    "[calculix][embedded]") {
  const auto exe = calib::test::ccx::ccx_or_skip();
  if (!exe) return;
  const TwoHexCord m = two_hex_cord();
  const cx::Deck with = deck(m, true), without = deck(m, false);
  // Cord nodes with hosts in XMAX or XMIN: the deck prints their own RF (set TIED_RF).
  const std::string text = cx::deck_text(with);
  CHECK(text.find("*NODE PRINT, NSET=TIED_RF\nRF\n") != std::string::npos);
  CHECK(cx::deck_text(without).find("TIED_RF") == std::string::npos);
  const cx::RunResult rc = cx::run(with, {.ccx = *exe, .threads = 1});
  const cx::RunResult rr = cx::run(without, {.ccx = *exe, .threads = 1});
  const auto& grip = rc.reactions("XMAX");
  const auto& grip_raw = rc.dat.reactions.at("XMAX");
  const auto& rubber = rr.reactions("XMAX");
  const auto& far = rc.reactions("XMIN");
  const auto& far_rubber = rr.reactions("XMIN");
  REQUIRE(grip.size() == 4);
  REQUIRE(rubber.size() == grip.size());
  for (std::size_t i = 0; i < grip.size(); ++i) {
    REQUIRE(rubber[i].time == grip[i].time);
    const auto Fc = cord_force(grip[i].time);
    const double Fn = std::hypot(Fc[0], Fc[1], Fc[2]);
    // ccx prints RF with 7 significant digits (|RF| ~ 100-300 N: 5e-5 N each): 1e-5 of the cord
    // force (2e-3 N at the end) bounds the print rounding of the three totals involved.
    for (int d = 0; d < 3; ++d) {
      CHECK(grip[i].value[d] - rubber[i].value[d] == Approx(Fc[d]).margin(1e-5 * Fn));
      CHECK(far[i].value[d] - far_rubber[i].value[d] == Approx(-Fc[d]).margin(1e-5 * Fn));
      // What ccx itself sums over the face: the rubber's force alone (a host's RF leaves out
      // what its *EQUATION passes on, calculix.hpp), the defect set_forces() corrects.
      CHECK(grip_raw[i].value[d] == Approx(rubber[i].value[d]).margin(1e-5 * Fn));
    }
    std::printf(
        "t %.2f: cord force (%.4f, %.4f, %.4f) N closed form (%.4f, %.4f, %.4f); ccx's own RF "
        "total %.4f of %.4f N in x\n",
        grip[i].time, grip[i].value[0] - rubber[i].value[0], grip[i].value[1] - rubber[i].value[1],
        grip[i].value[2] - rubber[i].value[2], Fc[0], Fc[1], Fc[2], grip_raw[i].value[0],
        grip[i].value[0]);
  }
  CHECK(cord_force(1.0)[0] > 150.0);  // the case is not trivial: lambda_c = 1.30 at the end
}
