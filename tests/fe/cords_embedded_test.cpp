// EmbeddedCords (calib/fe/embedded.hpp, docs/theory.md 3.4): inverse trilinear map, host search,
// mass/momentum preservation, and embedded == shared-node cords when the cord nodes coincide with
// mesh nodes (the same problem solved two ways).
#include "calib/fe/embedded.hpp"
#include "calib/fe/mesh.hpp"
#include "calib/fe/model.hpp"
#include "cords_harness.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>

using namespace calib::fe;

namespace {
using cords_test::kA;
using cords_test::kE;
using cords_test::kRho;
using cords_test::kRubber;

std::vector<Index> flat(const HexConnectivity& h) {
  std::vector<Index> c;
  for (const auto& e : h) c.insert(c.end(), e.begin(), e.end());
  return c;
}

double total(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

std::array<double, 3> momentum(const Nodes& n) {
  std::array<double, 3> p{0, 0, 0};
  for (std::size_t i = 0; i < n.size(); ++i)
    for (int d = 0; d < 3; ++d) p[d] += n.m[i] * n.v[d][i];
  return p;
}
}  // namespace

TEST_CASE("trilinear inverse map recovers natural coordinates in a distorted hex",
          "[cords][embedded]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(-0.2, 0.2);
  const std::array<std::array<double, 3>, 8> corner{{{-1, -1, -1},
                                                     {1, -1, -1},
                                                     {1, 1, -1},
                                                     {-1, 1, -1},
                                                     {-1, -1, 1},
                                                     {1, -1, 1},
                                                     {1, 1, 1},
                                                     {-1, 1, 1}}};
  std::array<std::array<double, 3>, 8> Xc{};
  for (int I = 0; I < 8; ++I)
    for (int d = 0; d < 3; ++d)
      Xc[I][d] = (d == 0 ? 2.5 : d == 1 ? 1.5 : 1.0) * (corner[I][d] + w(rng));
  // Sum N = 1 and partition of unity of the derivatives.
  const auto N0 = hex_shape({0.3, -0.2, 0.9});
  CHECK(std::accumulate(N0.begin(), N0.end(), 0.0) == Approx(1.0).epsilon(1e-15));
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::array<double, 3> xi{u(rng), u(rng), u(rng)};
    const auto N = hex_shape(xi);
    std::array<double, 3> p{0, 0, 0};
    for (int I = 0; I < 8; ++I)
      for (int d = 0; d < 3; ++d) p[d] += N[I] * Xc[I][d];
    std::array<double, 3> found{};
    REQUIRE(trilinear_natural_coordinates(Xc, p, found));
    for (int d = 0; d < 3; ++d) worst = std::max(worst, std::abs(found[d] - xi[d]));
  }
  CHECK(worst < 1e-12);
  // A point well outside: Newton converges to |xi| > 1 (or fails): either way not accepted.
  std::array<double, 3> xi{};
  const bool ok = trilinear_natural_coordinates(Xc, {9.0, 0.0, 0.0}, xi);
  CHECK((!ok || std::abs(xi[0]) > 1.0 + 1e-8));
}

TEST_CASE("embedding straight cords at 30 deg in a distorted mesh: hosts, mass, momentum",
          "[cords][embedded]") {
  Nodes nodes;
  const auto blk = add_block(nodes, {.nx = 8, .ny = 4, .nz = 2, .lx = 20, .ly = 10, .lz = 3.3});
  distort(nodes, blk.interior_nodes(), 0.2 * 1.25, 11);
  const std::size_t n_mesh = nodes.size();
  CableSet cords("cords", {kE, kA}, kRho);
  const auto made = make_straight_cords(nodes, cords,
                                        {.lo = {0, 0, 0},
                                         .hi = {20, 10, 3.3},
                                         .angle = std::numbers::pi / 6,
                                         .spacing = 1.7,
                                         .phase = 0.3,
                                         .z = {0.8, 1.65, 2.5},
                                         .node_spacing = 0.9});
  REQUIRE(made.cord_count > 10);
  REQUIRE(made.cable_count == made.nodes.size() - made.cord_count);
  for (std::size_t e = made.first_cable; e < made.first_cable + made.cable_count; ++e) {
    CHECK(cords.reference_length(e) <= 0.9 + 1e-12);
    const double dx = nodes.X[0][cords.node2(e)] - nodes.X[0][cords.node1(e)];
    const double dy = nodes.X[1][cords.node2(e)] - nodes.X[1][cords.node1(e)];
    CHECK(std::atan2(dy, dx) == Approx(std::numbers::pi / 6).epsilon(1e-10));
  }
  // Interior nodes are distorted, so hosts are not boxes: the inverse map must be exact.
  const auto conn = flat(blk.hexes);
  EmbeddedCords tie(nodes, conn, made.nodes);
  REQUIRE(tie.size() == made.nodes.size());
  double worst = 0.0;
  for (std::size_t b = 0; b < tie.size(); ++b) {
    for (int d = 0; d < 3; ++d) {
      double s = 0.0;
      for (int I = 0; I < 8; ++I) s += tie.weights(b)[I] * nodes.X[d][tie.host_nodes(b)[I]];
      worst = std::max(worst, std::abs(s - nodes.X[d][tie.node(b)]));
    }
    CHECK(std::max({std::abs(tie.xi(b)[0]), std::abs(tie.xi(b)[1]), std::abs(tie.xi(b)[2])}) <=
          1.0 + 1e-8);
  }
  CHECK(worst < 1e-12);
  CHECK_THROWS_AS(EmbeddedCords(nodes, conn, std::vector<Index>{0}),
                  std::invalid_argument);  // a hex node
  Nodes outside = nodes;
  const Index far = outside.add(25.0, 5.0, 1.0);
  CHECK_THROWS_AS(EmbeddedCords(outside, conn, std::vector<Index>{far}), std::runtime_error);

  // Mass: the cord mass moves to the hosts, total unchanged, cord nodes left with none.
  std::vector<double> m(nodes.size(), 0.0);
  HexSet rubber("rubber", nodes, blk.hexes, kRubber, kRho);
  rubber.add_mass(m);
  cords.add_mass(m);
  const double before = total(m);
  CHECK(before == Approx(kRho * (20 * 10 * 3.3) + cords.total_mass()).epsilon(1e-12));
  tie.transfer_mass(m);
  CHECK(total(m) == Approx(before).epsilon(1e-14));
  for (Index b : made.nodes) CHECK(m[b] == 0.0);

  // Momentum: free block with random host velocities and stretched cords, no supports. The
  // host-lumped momentum is the physical one (cord mass at v_b = sum N v_I), and it is
  // conserved by the cycle because the force transfer keeps sum f (sum N = 1).
  Model model;
  model.nodes() = nodes;
  model.add_hexes("rubber", blk.hexes, kRubber, kRho, BulkViscosity{0.0, 0.0});
  auto& c = model.add_set(std::make_unique<CableSet>(cords));
  auto& t = model.add_constraint(std::make_unique<EmbeddedCords>(model.nodes(), conn, made.nodes));
  t.couple(c);
  // A smooth velocity field (translation + stretching/shear modes): the integrator's energy
  // measure is only O(dt^2)-accurate for resolved modes, not for nodal white noise.
  for (std::size_t i = 0; i < n_mesh; ++i) {
    const double X = nodes.X[0][i], Y = nodes.X[1][i];
    model.nodes().v[0][i] = 1.0 + 3.0 * std::sin(std::numbers::pi * (X - 10) / 20);
    model.nodes().v[1][i] = -0.5 + 2.0 * std::sin(std::numbers::pi * (Y - 5) / 10) + 0.1 * X;
    model.nodes().v[2][i] = 0.3 - 0.05 * X;
  }
  model.initialize();
  t.sync(model.nodes());
  const auto p0 = momentum(model.nodes());
  // Physical momentum with the cord mass at its own nodes equals the lumped one.
  {
    std::array<double, 3> p_phys{0, 0, 0};
    std::vector<double> mh(nodes.size(), 0.0);
    model.sets()[0]->add_mass(mh);  // rubber only
    for (std::size_t i = 0; i < nodes.size(); ++i)
      for (int d = 0; d < 3; ++d) p_phys[d] += mh[i] * model.nodes().v[d][i];
    for (std::size_t e = 0; e < c.size(); ++e)
      for (Index a : {c.node1(e), c.node2(e)})
        for (int d = 0; d < 3; ++d) p_phys[d] += 0.5 * c.element_mass(e) * model.nodes().v[d][a];
    for (int d = 0; d < 3; ++d) CHECK(p_phys[d] == Approx(p0[d]).epsilon(1e-12));
  }
  double pscale = 0.0;
  for (std::size_t i = 0; i < n_mesh; ++i) pscale += model.nodes().m[i] * 4.0;
  double max_cord = 0.0;  // largest cord force seen: the transfer must have carried load
  model.run(0.3, Output::every_steps(1), [&](Model&) {
    for (std::size_t e = 0; e < c.size(); ++e) max_cord = std::max(max_cord, c.force(e));
  });
  REQUIRE(model.steps() > 200);
  const auto p1 = momentum(model.nodes());
  CAPTURE(max_cord, model.energies().relative_error(), p0[0], p1[0], p0[1], p1[1], p0[2], p1[2]);
  CHECK(max_cord > 1.0);
  for (int d = 0; d < 3; ++d) CHECK(std::abs(p1[d] - p0[d]) < 1e-12 * pscale);
  // (The Model's energy balance here is dominated by the hex set's own O(dt^2) error, which
  // is tested with the hex set (tests/fe); the embedding's share is isolated in the next test.)
}

TEST_CASE("embedding does no work: cords on mass-only hosts keep kinetic + cord energy",
          "[cords][embedded]") {
  // 3.4 step 4: with consistent mass and force transfer the constraint is workless, so on
  // hosts that carry mass but no stiffness, KE (mean of half steps) + cord energy is constant
  // up to the integrator's O(dt^2) error: halving dt must cut the error about four times. A
  // transfer that did work (wrong weights, lost mass) leaves an error that does not converge.
  struct Result {
    double err, ie, K0;
  };
  auto run_at = [](double fraction) {
    Nodes nodes;
    const auto blk = add_block(nodes, {.nx = 8, .ny = 4, .nz = 2, .lx = 20, .ly = 10, .lz = 3.3});
    distort(nodes, blk.interior_nodes(), 0.2 * 1.25, 5);
    const std::size_t n_mesh = nodes.size();
    CableSet cords("cords", {kE, kA}, kRho);
    const auto made = make_straight_cords(nodes, cords,
                                          {.lo = {0, 0, 0},
                                           .hi = {20, 10, 3.3},
                                           .angle = 0.4,
                                           .spacing = 2.1,
                                           .z = {1.0, 2.2},
                                           .node_spacing = 1.3});
    EmbeddedCords tie(nodes, flat(blk.hexes), made.nodes);
    tie.couple(cords);
    HexSet rubber("rubber", nodes, blk.hexes, kRubber, kRho);  // for its lumped mass only
    rubber.add_mass(nodes.m);
    cords.add_mass(nodes.m);
    tie.transfer_mass(nodes.m);
    for (std::size_t i = 0; i < n_mesh; ++i) {
      nodes.v[0][i] = 2.0 * std::sin(std::numbers::pi * nodes.X[0][i] / 20);
      nodes.v[1][i] = 1.0 * std::cos(std::numbers::pi * nodes.X[1][i] / 10);
    }
    tie.sync(nodes);
    cords_test::Harness run{nodes, {&cords}, {&tie}};
    CHECK(cords.stable_dt(nodes) == 1e300);  // every cable has embedded ends: the tie owns the step
    const double dt_c = tie.stable_dt(nodes);
    const double dt = fraction * dt_c;
    const int steps = static_cast<int>(std::lround(200 * dt_c / dt));  // same end time for every dt
    Result r{0.0, 0.0, run.kinetic_energy()};
    double ke_prev = r.K0;
    for (int s = 0; s < steps; ++s) {
      run.step(dt);
      const double ke = run.kinetic_energy();
      r.err = std::max(r.err, std::abs(0.5 * (ke + ke_prev) + cords.internal_energy() - r.K0));
      r.ie = std::max(r.ie, cords.internal_energy());
      ke_prev = ke;
    }
    return r;
  };
  const auto a = run_at(0.1), b = run_at(0.05);
  CAPTURE(a.K0, a.ie, a.err, b.err);
  CHECK(a.ie > 0.02 * a.K0);  // the cords took up energy
  CHECK(a.err < 0.02 * a.ie);
  CHECK(b.err < 0.35 * a.err);  // second order (0.25 ideal)
}

namespace {
// Tension of a 6 x 2 x 1 block (2.5 mm cells), left face fixed in x, right face pulled at
// 10 m/s; cords of the k = 3 diagonal family in the bottom and top layers, either between mesh
// nodes (shared) or between extra nodes at the same places (embedded). Returns the right-face
// reaction history and the cord force history.
struct Tension {
  std::vector<double> reaction, cord;
  double dt = 0.0;
};

Tension run_tension(bool embedded) {
  Model model;
  const auto blk =
      add_block(model.nodes(), {.nx = 6, .ny = 2, .nz = 1, .lx = 15, .ly = 5, .lz = 2.5});
  model.add_hexes("rubber", blk.hexes, kRubber, kRho);
  auto& cords = model.add_set(
      std::make_unique<CableSet>("cords", calib::models::CableLaw<double>{kE, kA}, kRho));
  std::vector<Index> extra;
  for (int k = 0; k <= 1; ++k) {
    auto id = [&](int i, int j) {
      if (!embedded) return blk.node(i, j, k);
      const Index m = blk.node(i, j, k);
      const Index e =
          model.nodes().add(model.nodes().X[0][m], model.nodes().X[1][m], model.nodes().X[2][m]);
      extra.push_back(e);
      return e;
    };
    // A fresh node per cable end in the embedded case (coincident nodes need not be merged).
    add_diagonal_cords(cords, model.nodes(), {.ni = 7, .nj = 3, .k = 3}, id);
  }
  if (embedded) {
    auto& tie = model.add_constraint(
        std::make_unique<EmbeddedCords>(model.nodes(), flat(blk.hexes), extra));
    tie.couple(cords);
  }
  model.bc().fix(blk.face(Face::xmin), kDofX);
  model.bc().fix(NodeSet{blk.node(0, 0, 0)}, kDofAll);
  model.bc().fix(blk.face(Face::zmin), kDofZ);
  const auto right = blk.face(Face::xmax);
  model.bc().prescribe_velocity(right, 0, smooth_ramp(10.0, 0.05));
  Tension out;
  model.run(0.3, Output::every_steps(5), [&](Model& m) {
    out.reaction.push_back(m.reaction(right)[0]);
    double s = 0.0;
    for (std::size_t e = 0; e < cords.size(); ++e) s += cords.force(e);
    out.cord.push_back(s);
  });
  out.dt = model.dt();
  return out;
}
}  // namespace

TEST_CASE("embedded cord on coincident nodes == shared-node cord (force-displacement to 1e-10)",
          "[cords][embedded]") {
  const auto shared = run_tension(false);
  const auto emb = run_tension(true);
  REQUIRE(shared.reaction.size() == emb.reaction.size());
  REQUIRE(shared.reaction.size() > 20);
  double scale = 0.0, diff = 0.0, cscale = 0.0, cdiff = 0.0;
  for (std::size_t k = 0; k < shared.reaction.size(); ++k) {
    scale = std::max(scale, std::abs(shared.reaction[k]));
    diff = std::max(diff, std::abs(shared.reaction[k] - emb.reaction[k]));
    cscale = std::max(cscale, shared.cord[k]);
    cdiff = std::max(cdiff, std::abs(shared.cord[k] - emb.cord[k]));
  }
  CAPTURE(scale, diff, cscale, cdiff, emb.dt, shared.dt);
  CHECK(cscale > 10.0);  // cords loaded (N), so the comparison means something
  CHECK(diff <= 1e-10 * scale);
  CHECK(cdiff <= 1e-10 * cscale);
  CHECK(emb.dt == Approx(shared.dt).epsilon(1e-12));
}

TEST_CASE(
    "embedded cord step: exact two-stencil eigenvalue, never below the smallest-host-mass bound",
    "[cords][embedded]") {
  Nodes nodes;
  const auto blk = add_block(nodes, {.nx = 1, .ny = 1, .nz = 1, .lx = 2, .ly = 2, .lz = 2});
  const Index a = nodes.add(0.5, 1.0, 1.0),
              b = nodes.add(1.5, 1.0, 1.0);  // xi1 = -0.5 and +0.5, centre
  CableSet cord("c", {kE, kA}, kRho);
  cord.add(nodes, a, b);
  EmbeddedCords tie(nodes, flat(blk.hexes), std::vector<Index>{a, b});
  tie.couple(cord);
  nodes.m.assign(nodes.size(), 0.0);
  for (int I = 0; I < 8; ++I) nodes.m[blk.hexes[0][I]] = 1e-3 * (1 + I);  // unequal host masses
  const auto Na = hex_shape({-0.5, 0, 0}), Nb = hex_shape({0.5, 0, 0});
  double s = 0.0, m_min = 1e300;
  for (int I = 0; I < 8; ++I) {
    const double mI = nodes.m[blk.hexes[0][I]];
    s += (Na[I] - Nb[I]) * (Na[I] - Nb[I]) / mI;
    m_min = std::min(m_min, mI);
  }
  const double K = kE * kA / 1.0;
  CHECK(tie.stable_dt(nodes) == Approx(2.0 / std::sqrt(K * s)).epsilon(1e-13));
  CHECK(tie.stable_dt(nodes) >=
        2.0 * std::sqrt(m_min * m_min / (2 * m_min * K)));  // 3.4 step 5 bound
  for (int d = 0; d < 3; ++d) CHECK(tie.xi(0)[d] == Approx(d == 0 ? -0.5 : 0.0).margin(1e-14));
}

namespace {
// Homogeneous deformation of two hexes (2 x 1 x 1 mm) with one cord embedded at 22 deg in the
// mid-plane z = 0.5, from the xmin face to the xmax face in four segments (end nodes on the
// gripped faces, one node on the face the two hexes share). Every hex node moves with the
// constant velocity (F - I) X / T, so at time t the hex nodes sit at F(t) X, F(t) = I + (t / T)
// (F - I), and the trilinear interpolation (exact for an affine field) puts every cord node at
// F(t) X_b: every segment has the stretch lambda_c = |F(t) a0| of the cord direction a0 and,
// with the linear cable law F = (E CA / L0) (L - L0) (docs/theory.md 3.1), the force
// E CA (lambda_c - 1), which the xmax face must carry along F a0 / lambda_c beyond the rubber's
// part (the same run without the cord: the hex motion is prescribed, so the rubber's forces are
// the same). The ccx side of the same case: tests/decks/calculix_embedded_test.cpp.
constexpr double kAngle22 = 22.0 * std::numbers::pi / 180.0, kCA = 2.6;
constexpr std::array<std::array<double, 3>, 3> kFend{
    {{1.3, 0.15, 0.0}, {0.0, 0.85, 0.0}, {0.0, 0.0, 0.95}}};

struct Homogeneous {
  std::array<double, 3> grip{};     // reaction on the xmax face at output_time()
  std::vector<double> cable_force;  // per segment
  std::vector<std::array<double, 3>> cord_x,
      cord_X;      // cord node positions at output_time(), reference
  double s = 0.0;  // output_time() / T
};

Homogeneous run_homogeneous(bool with_cord) {
  Model model;
  const auto blk =
      add_block(model.nodes(), {.nx = 2, .ny = 1, .nz = 1, .lx = 2.0, .ly = 1.0, .lz = 1.0});
  const Index n_hex = static_cast<Index>(model.nodes().size());
  model.add_hexes("rubber", blk.hexes, calib::models::MooneyRivlin027<double>{0.6, 3.9, 0.495},
                  kRho);
  std::vector<Index> cord;
  CableSet* cables = nullptr;
  if (with_cord) {
    cables = &model.add_set(
        std::make_unique<CableSet>("cords", calib::models::CableLaw<double>{kE, kCA}, kRho));
    for (int k = 0; k <= 4; ++k) {
      const double x = 0.5 * k;
      cord.push_back(model.nodes().add(x, 0.1 + x * std::tan(kAngle22), 0.5));
      if (k > 0) cables->add(model.nodes(), cord[k - 1], cord[k]);
    }
    auto& tie =
        model.add_constraint(std::make_unique<EmbeddedCords>(model.nodes(), flat(blk.hexes), cord));
    tie.couple(*cables);
  }
  const double T = 0.5;  // ms (~500 steps); every DOF is prescribed, so the rate does not matter
  for (Index n = 0; n < n_hex; ++n)
    for (int i = 0; i < 3; ++i) {
      double u = 0.0;
      for (int j = 0; j < 3; ++j) u += (kFend[i][j] - (i == j ? 1.0 : 0.0)) * model.nodes().X[j][n];
      model.bc().prescribe_velocity(NodeSet{n}, i, [v = u / T](double) { return v; });
    }
  Homogeneous out;
  const auto xmax = blk.face(Face::xmax);
  model.run(T, Output::every_time(T), [&](Model& m) {
    if (m.steps() == 0) return;
    out.s = m.output_time() / T;
    out.grip = m.reaction(xmax);
    out.cable_force.clear();
    out.cord_x.clear();
    out.cord_X.clear();
    if (cables)
      for (std::size_t e = 0; e < cables->size(); ++e) out.cable_force.push_back(cables->force(e));
    for (Index b : cord) {
      out.cord_x.push_back(
          {m.position_at_output(b, 0), m.position_at_output(b, 1), m.position_at_output(b, 2)});
      out.cord_X.push_back({m.nodes().X[0][b], m.nodes().X[1][b], m.nodes().X[2][b]});
    }
  });
  return out;
}
}  // namespace

TEST_CASE(
    "embedded cord under homogeneous deformation: each segment E CA (lambda - 1), the grip that "
    "force along F a0",
    "[cords][embedded]") {
  const auto with = run_homogeneous(true), without = run_homogeneous(false);
  REQUIRE(with.s == Approx(without.s).epsilon(1e-12));
  REQUIRE(with.s > 0.99);
  const double s = with.s;
  std::array<std::array<double, 3>, 3> F{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      F[i][j] = (i == j ? 1.0 : 0.0) + s * (kFend[i][j] - (i == j ? 1.0 : 0.0));
  const std::array<double, 3> a0{std::cos(kAngle22), std::sin(kAngle22), 0.0};
  std::array<double, 3> a{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i] += F[i][j] * a0[j];
  const double lam = std::hypot(a[0], a[1], a[2]);
  const double N = kE * kCA * (lam - 1.0);
  CAPTURE(s, lam, N);
  CHECK(lam > 1.29);  // 30 % cord strain: the case is not trivial
  // Positions: the tie reproduces the affine field (round-off of x = X + sum v dt over ~500 steps).
  for (std::size_t b = 0; b < with.cord_x.size(); ++b)
    for (int i = 0; i < 3; ++i) {
      double x = 0.0;
      for (int j = 0; j < 3; ++j) x += F[i][j] * with.cord_X[b][j];
      CHECK(with.cord_x[b][i] == Approx(x).margin(1e-12));
    }
  // Forces: the same to round-off (relative 1e-9 covers the ~500-step accumulation of x).
  REQUIRE(with.cable_force.size() == 4);
  for (double f : with.cable_force) CHECK(f == Approx(N).epsilon(1e-9));
  for (int i = 0; i < 3; ++i)
    CHECK(with.grip[i] - without.grip[i] == Approx(N * a[i] / lam).margin(1e-9 * N));
}
