// Virtual-laboratory bookkeeping: meshes, cord layout and angle, reduced density, curve
// helpers, synthetic noise. Instant (no time integration).
#include "specimens/meshes.hpp"
#include "specimens/specimen.hpp"
#include "synthetic/synthetic.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace calib::specimens;

TEST_CASE("tension meshes have the paper's element size and an ~18 deg shared-node cord angle",
          "[specimens]") {
  const auto m = table1_material();
  const Built bx = build(m, Setup::paper(Test::tension_x));
  // [KM07] §3: 2.22 x 2.27 x 1.67 mm -> 75/33 x 20/9 x 10/6.
  CHECK(bx.setup.lx / bx.setup.nx == Approx(2.2727).epsilon(1e-4));
  CHECK(bx.setup.ly / bx.setup.ny == Approx(2.2222).epsilon(1e-4));
  CHECK(bx.setup.lz / bx.setup.nz == Approx(1.6667).epsilon(1e-4));
  CHECK(bx.cord_angle_deg == Approx(18.05).margin(0.01));
  CHECK(std::abs(bx.cord_angle_deg - 18.0) < 0.1);  // Table 1: ~18 deg
  CHECK(bx.rubber_volume == Approx(75.0 * 20.0 * 10.0).epsilon(1e-12));
  CHECK(bx.area0 == Approx(200.0));
  CHECK(bx.gauge_length == Approx(75.0));
  // Four layers x stride-3 diagonals: r = 4 A / (dy cos(theta) h) = 0.568 for the infinite
  // sheet; the paper quotes 0.567 (§4). Clipping at the edges costs nothing here because the
  // cords end on the specimen's faces.
  CHECK(bx.volume_fraction == Approx(0.567).epsilon(0.005));
  CHECK(bx.reduced_density / m.rho0 == Approx(1.0 / (1.0 + bx.volume_fraction)));

  const Built by = build(m, Setup::paper(Test::tension_y));
  CHECK(by.cord_angle_deg ==
        Approx(std::atan((75.0 / 33) / (3 * 20.0 / 9)) * 180 / std::numbers::pi));
  CHECK(by.cord_angle_deg < 19.0);
  CHECK(by.volume_fraction == Approx(0.56).epsilon(0.03));
}

TEST_CASE("the prism reproduces the paper's 18.4 deg and 0.737 rho0", "[specimens]") {
  const auto m = table1_material();
  const Built b = build(m, Setup::paper(Test::compression_prism));
  CHECK(b.setup.lx == Approx(22.156).margin(0.01));  // R sqrt(pi), §3
  CHECK(b.setup.lx / b.setup.nx == Approx(2.46).margin(0.005));
  CHECK(b.cord_angle_deg == Approx(18.43).margin(0.01));
  CHECK(b.reduced_density / m.rho0 == Approx(0.737).margin(0.002));  // §5
  CHECK(b.area0 == Approx(std::numbers::pi * 12.5 * 12.5).epsilon(1e-9));
}

TEST_CASE("O-grid cylinder: volume of the 25 mm x 18 mm cylinder, positive Jacobians",
          "[specimens]") {
  calib::fe::Nodes nodes;
  const CylinderMesh c = add_cylinder(nodes, 12.5, 18.0, 8, 3, 11);
  double v = 0;
  for (const auto& h : c.hexes) {
    const double vh = calib::fe::hex_volume(nodes, h);
    REQUIRE(vh > 0);
    v += vh;
  }
  // Polygon with 32 sides: pi R^2 * sin(2 pi / 32) 32 / (2 pi) = 0.9936 of the circle.
  CHECK(v == Approx(std::numbers::pi * 12.5 * 12.5 * 18.0).epsilon(0.01));
  CHECK(c.hexes.size() == (64 + 4 * 8 * 3) * 11u);
  CHECK(c.bottom.size() == c.top.size());
  // The HexSet accepts it (throws on a non-positive Gauss-point Jacobian).
  CHECK_NOTHROW(build(table1_material(), Setup::paper(Test::compression_cylinder)));
}

TEST_CASE("cord layers: equal z spacing, snapped to node planes for shared nodes", "[specimens]") {
  CHECK(layer_heights(10.0, 4) == std::vector<double>{1.25, 3.75, 6.25, 8.75});
  CHECK(layer_planes(6, 4) == std::vector<int>{1, 2, 4, 5});
  CHECK(layer_planes(12, 4) == std::vector<int>{2, 5, 8, 11});
  CHECK_THROWS(layer_planes(2, 4));
}

TEST_CASE("embedded cords: same spacing, same volume fraction, the material's angle",
          "[specimens]") {
  auto m = table1_material();
  Setup s = Setup::paper(Test::tension_x);
  const Built shared = build(m, s);
  s.cords = CordPlacement::embedded;
  m.cord_angle_deg = shared.cord_angle_deg;
  const Built emb = build(m, s);
  REQUIRE(emb.cords != nullptr);
  CHECK(!emb.cord_nodes.empty());
  CHECK(emb.cord_angle_deg == Approx(shared.cord_angle_deg));
  CHECK(emb.volume_fraction == Approx(shared.volume_fraction).epsilon(0.05));
  m.cord_angle_deg = 25.0;  // any angle: the point of embedding (docs/theory.md 3.4)
  CHECK(build(m, s).cord_angle_deg == Approx(25.0));
}

TEST_CASE("refined() halves the elements and keeps the cords (shared-node and embedded)",
          "[specimens]") {
  const auto m = table1_material();
  for (Test t : {Test::tension_y, Test::compression_prism}) {
    for (CordPlacement c : {CordPlacement::shared_node, CordPlacement::embedded}) {
      Setup s = Setup::paper(t);
      s.cords = c;
      // Embedded on the halved tension_y: every cord node near y = 72.7 mm must find its host
      // hex, although the natural-coordinate residual there is at the coordinates' round-off
      // (the tolerance of calib/fe/embedded.cpp).
      const Built a = build(m, s), b = build(m, s.refined(2));
      CHECK(b.rubber->size() == 8 * a.rubber->size());
      CHECK(b.cord_angle_deg == Approx(a.cord_angle_deg));
      CHECK(b.cord_length == Approx(a.cord_length).epsilon(0.02));
      CHECK(b.volume_fraction == Approx(a.volume_fraction).epsilon(0.02));
    }
  }
}

// Setup::cord_cut_length: the cut cords of the compression prism are force-free over a fixed
// length from each lateral face, so the load-carrying cord length is the mesh's and the
// placement's no more. Before (only the segment ending on a face cut: 7.79 mm of cord per end on
// the paper's shared-node mesh, 3.89 mm halved, <= 2.5 mm embedded) the halved and the
// embedded prisms pulled on nodes closer to the free faces and inverted an element at 66-70 %.
TEST_CASE("prism: the force-free cut cord ends are the same length on every mesh and placement",
          "[specimens]") {
  const auto m = table1_material();
  const auto carrying = [](const Built& b) {
    const auto& X = b.model.nodes().X;
    double L = 0;
    for (std::size_t e = 0; e < b.cords->size(); ++e) {
      const auto p = b.cords->node1(e), q = b.cords->node2(e);
      L += std::sqrt(std::pow(X[0][q] - X[0][p], 2) + std::pow(X[1][q] - X[1][p], 2) +
                     std::pow(X[2][q] - X[2][p], 2));
    }
    return L;
  };
  const Setup paper = Setup::paper(Test::compression_prism);
  CHECK(paper.cord_cut_length == Approx(std::hypot(3 * paper.lx / 9, paper.ly / 9)));
  for (CordPlacement c : {CordPlacement::shared_node, CordPlacement::embedded}) {
    Setup s = paper;
    s.cords = c;
    double ref = 0;
    for (int f : {1, 2}) {
      const Setup r = s.refined(f);
      CHECK(r.cord_cut_length == paper.cord_cut_length);  // a length, kept by refined()
      const double L = carrying(build(m, r));
      if (f == 1) ref = L;
      Setup old = r;
      old.cord_cut_length = 0;  // the rule before: only the segments that end on a face
      const double L_old = carrying(build(m, old));
      std::printf(
          "prism %s x%d: load-carrying cord length %.1f mm (paper mesh %.1f), %.1f mm with only "
          "the end segments cut\n",
          to_string(c), f, L, ref, L_old);
      // Shared-node: the same lines cut at the same length, to round-off. Embedded: the same
      // lines, but the cut falls on whole cord segments (node spacing min(dx, dy), 2.5 mm on the
      // paper mesh): up to one segment per cord end, ~10 %.
      CHECK(L == Approx(ref).epsilon(c == CordPlacement::shared_node ? 1e-9 : 0.10));
      // The mesh dependence removed: halved shared-node 2.3x, embedded 2.5-3x the load-carrying
      // length.
      if (f == 2 || c == CordPlacement::embedded) CHECK(L_old > 2 * ref);
    }
  }
}

TEST_CASE("bad set-ups are rejected", "[specimens]") {
  auto m = table1_material();
  Setup s = Setup::fast(Test::tension_x);
  s.speed = 0;
  CHECK_THROWS_AS(build(m, s), std::invalid_argument);
  s = Setup::fast(Test::tension_x);
  m.cord_area = 0;
  CHECK_THROWS_AS(build(m, s), std::invalid_argument);
  m = table1_material();
  s = Setup::fast(Test::compression_prism);
  s.cord_cut_length = -1.0;
  CHECK_THROWS_AS(build(m, s), std::invalid_argument);
  CHECK_THROWS_AS(test_from_string("tension_z"), std::invalid_argument);
  CHECK(test_from_string("gas-gun") == Test::gas_gun);
}

TEST_CASE("Curve interpolation and columns", "[specimens]") {
  Curve c;
  c.columns = {{"strain", "strain", "-", {0.0, 0.1, 0.2}},
               {"stress", "stress", "MPa", {0.0, 1.0, 4.0}}};
  CHECK(c.interpolate("strain", "stress", 0.15) == Approx(2.5));
  CHECK(c.interpolate("strain", "stress", 1.0) == Approx(4.0));
  CHECK_THROWS_AS(c.column("load"), std::out_of_range);
}

TEST_CASE("synthetic noise: seeded, reproducible, 2 % multiplicative", "[specimens]") {
  Curve c;
  c.columns = {{"stress", "stress", "MPa", std::vector<double>(20001, 10.0)}};
  Curve d = c, e = c;
  add_multiplicative_noise(c, "stress", 0.02, 7);
  add_multiplicative_noise(d, "stress", 0.02, 7);
  add_multiplicative_noise(e, "stress", 0.02, 8);
  CHECK(c.column("stress").values == d.column("stress").values);
  CHECK(c.column("stress").values != e.column("stress").values);
  CHECK(c.column("stress").values[0] == 10.0);  // the zero-load first point is left alone
  double mean = 0, var = 0;
  const auto& v = c.column("stress").values;
  for (std::size_t i = 1; i < v.size(); ++i) mean += v[i] / 10.0 - 1.0;
  mean /= (v.size() - 1);
  for (std::size_t i = 1; i < v.size(); ++i) var += std::pow(v[i] / 10.0 - 1.0 - mean, 2);
  var /= (v.size() - 2);
  CHECK(std::abs(mean) < 4 * 0.02 / std::sqrt(20000.0));
  CHECK(std::sqrt(var) == Approx(0.02).epsilon(0.03));
}
