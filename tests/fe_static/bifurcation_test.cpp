// Tangent stability tools (calib/fe/static/tangent_spectrum.hpp) against closed forms, the
// frictionless-wall static path against the homogeneous closed form, and the stability of the
// homogeneous compression path of the prism (docs/prism-bifurcation.md). Every measured number
// is printed.
#include "bifurcation_util.hpp"
#include "static_test_util.hpp"

#include "calib/fe/rigid_wall.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <numbers>

using namespace calib::fe;
using namespace calib::fe::test;

namespace {

// 1-D Dirichlet Laplacian tridiag(-1, 2, -1) of size n minus sigma I, lower triangle:
// eigenvalues 2 - 2 cos(k pi / (n + 1)) - sigma, k = 1..n (closed form).
Eigen::SparseMatrix<double> laplacian(int n, double sigma) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0 - sigma);
    if (i + 1 < n) t.emplace_back(i + 1, i, -1.0);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}
double laplacian_eigenvalue(int n, int k) {
  return 2.0 - 2.0 * std::cos(k * std::numbers::pi / (n + 1));
}

}  // namespace

TEST_CASE("Sylvester inertia and lowest eigenpairs of a shifted Laplacian match the closed form",
          "[fe_static][stability]") {
  const int n = 200;
  const double sigma = 0.05;  // between eigenvalues 14 and 15 of n = 200
  long expect_neg = 0;
  for (int k = 1; k <= n; ++k) expect_neg += laplacian_eigenvalue(n, k) < sigma;
  const auto in = sylvester_inertia(laplacian(n, sigma));
  REQUIRE(in);
  std::printf(
      "[stability] Laplacian n %d - %.2f I: inertia (-%ld, 0 %ld, +%ld), closed form %ld "
      "negative\n",
      n, sigma, in->negative, in->zero, in->positive, expect_neg);
  CHECK(expect_neg == 14);
  CHECK(in->negative == expect_neg);
  CHECK(in->positive == n - expect_neg);

  // Weighted pencil A phi = lambda W phi with W = w I: lambda_k = (eig_k - sigma) / w; the three
  // lowest, the first negative. Tolerance: the subspace iteration converges to 1e-9 relative
  // residual, i.e. ~1e-9 relative in lambda - shift; 1e-7 absolute on O(0.05) values is loose.
  const double w = 2.5;
  const auto sp =
      lowest_eigenpairs(laplacian(n, sigma), Eigen::VectorXd::Constant(n, w), {.count = 3});
  REQUIRE(sp.converged);
  for (int k = 0; k < 3; ++k) {
    const double ref = (laplacian_eigenvalue(n, k + 1) - sigma) / w;
    std::printf("[stability]   lambda_%d %.12f closed form %.12f (%d iterations, shift %.3e)\n",
                k + 1, sp.values[k], ref, sp.iterations, sp.shift);
    CHECK(sp.values[k] == Approx(ref).margin(1e-7));
    CHECK(sp.vectors[k].squaredNorm() * w == Approx(1.0).epsilon(1e-9));  // W-normalised
  }
  CHECK(sp.inertia.negative == expect_neg);
}

TEST_CASE("lowest_eigenpairs returns both copies of a repeated eigenvalue",
          "[fe_static][stability]") {
  // diag(L, L): every eigenvalue twice (the two buckling directions of a square prism are such a
  // pair); a single-vector method would return one copy and then the next eigenvalue.
  const int n = 60;
  Eigen::SparseMatrix<double> L = laplacian(n, 0.0), A(2 * n, 2 * n);
  std::vector<Eigen::Triplet<double>> t;
  for (int b = 0; b < 2; ++b)
    for (int j = 0; j < n; ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
        t.emplace_back(b * n + it.row(), b * n + j, it.value());
  A.setFromTriplets(t.begin(), t.end());
  const auto sp = lowest_eigenpairs(A, {}, {.count = 4});
  REQUIRE(sp.converged);
  const double l1 = laplacian_eigenvalue(n, 1), l2 = laplacian_eigenvalue(n, 2);
  std::printf(
      "[stability] diag(L, L): %.10f %.10f %.10f %.10f, closed form %.10f (x2) %.10f (x2)\n",
      sp.values[0], sp.values[1], sp.values[2], sp.values[3], l1, l2);
  CHECK(sp.values[0] == Approx(l1).epsilon(1e-8));
  CHECK(sp.values[1] == Approx(l1).epsilon(1e-8));
  CHECK(sp.values[2] == Approx(l2).epsilon(1e-8));
  CHECK(sp.values[3] == Approx(l2).epsilon(1e-8));
}

TEST_CASE("frictionless walls: the static path of a compressed block stays homogeneous to 70 %",
          "[fe_static][walls]") {
  // A 4 x 4 x 3 block (10 x 10 x 8 mm) between a fixed wall and a platen with friction 0: the
  // static path ties only the normal DOF of the touching nodes and holds the in-plane rigid
  // motions by a load-free 3-2-1 support, so the solution is the homogeneous uniaxial state and
  // the platen stress must be the closed form (models/homogeneous.hpp) to the Newton tolerance
  // (the homogeneous state is exact for the F-bar hex). With stick walls the same block gives a
  // stress 76 % higher at 70 % (barrelling; measured 414 against 236 MPa), so the test separates
  // the two contact laws.
  const BlockSpec spec{.nx = 4, .ny = 4, .nz = 3, .lx = 10.0, .ly = 10.0, .lz = 8.0};
  const auto law = bifurcation_law();
  Model m;
  auto blk = add_block(m.nodes(), spec);
  m.add_hexes("rubber", blk.hexes, law, 1.02e-3);
  const NodeSet all = nodes_of(blk.hexes);
  RigidWall::Options bottom{.point = {0, 0, 0}, .normal = {0, 0, 1}, .friction = 0.0};
  RigidWall::Options top{.point = {0, 0, spec.lz},
                         .normal = {0, 0, -1},
                         .friction = 0.0,
                         .motion = RigidWall::Motion::prescribed_velocity,
                         .velocity = 1.0};
  m.add_constraint(std::make_unique<RigidWall>("anvil", bottom, all));
  auto& platen = m.add_constraint(std::make_unique<RigidWall>("platen", top, all));
  StaticOptions opt;
  opt.t_end = 0.7 * spec.lz;
  opt.output_dt = 0.1 * spec.lz;
  opt.max_newton_iterations = 50;
  double worst = 0.0, last_strain = 0.0, max_lateral_shear = 0.0;
  const Index corner = blk.node(spec.nx, spec.ny, spec.nz), corner0 = blk.node(spec.nx, spec.ny, 0);
  solve_static_path(m, opt, [&](Model& mm, const StaticState& s) {
    if (s.time() == 0.0) return;
    const double e = s.time() / spec.lz;
    const double P = s.wall_force(platen) / (spec.lx * spec.ly);
    const double Pc =
        -calib::models::homogeneous_compressible(calib::models::Mode::uniaxial, law, 1.0 - e).P;
    // Homogeneous: the top and bottom corners of one vertical edge stay above each other.
    const auto& x = mm.nodes().x;
    max_lateral_shear = std::max(
        max_lateral_shear, std::hypot(x[0][corner] - x[0][corner0], x[1][corner] - x[1][corner0]));
    worst = std::max(worst, std::abs(P / Pc - 1));
    last_strain = e;
    std::printf(
        "[frictionless] strain %.2f: platen %.6f MPa, closed form %.6f, rel %.1e, tied %zu\n", e, P,
        Pc, P / Pc - 1, s.wall_contact_count(platen));
  });
  CHECK(last_strain == Approx(0.7));
  CHECK(worst < 1e-6);
  CHECK(max_lateral_shear < 1e-8 * spec.lx);
}

TEST_CASE(
    "the frictionless prism loses stability above the refined-mesh crossing, below the surface "
    "limit",
    "[fe_static][stability]") {
  // The compression prism of [KM07] (22.16 x 22.16 x 18 mm, 9 x 9 x 11 hexes), C10 0.8, C01 3.1,
  // nu 0.495 (split form), frictionless platens: the first strain at which the free tangent of the
  // exact homogeneous state has a negative eigenvalue (inertia bisection), see
  // docs/prism-bifurcation.md for the table, the mode and the reference values.
  const auto t0 = std::chrono::steady_clock::now();
  Model m;
  const double side = 12.5 * std::sqrt(std::numbers::pi);
  auto blk = add_block(m.nodes(), {.nx = 9, .ny = 9, .nz = 11, .lx = side, .ly = side, .lz = 18.0});
  m.add_hexes("rubber", blk.hexes, bifurcation_law(), 1.02e-3);
  HomogeneousCompression hc(m, blk.face(Face::zmin), blk.face(Face::zmax), 18.0, bifurcation_law());
  // The homogeneous state is an equilibrium of the mesh (round-off: 1e-12 of the reaction).
  CHECK(hc.equilibrium_residual(0.3) < 1e-10);
  CHECK(hc.equilibrium_residual(0.6) < 1e-10);
  const double ecr = hc.critical_strain(0.30, 0.45, 1e-4);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Bulk check: a periodic lattice of the same hexes in the same homogeneous state is stable far
  // beyond (the loss of stability is structural, not an element instability).
  const auto lattice = lattice_stability(bifurcation_law(), side / 9, side / 9, 18.0 / 11, 0.75, 8);
  std::printf(
      "[stability] prism 9 x 9 x 11: critical strain %.4f (%.1f s); lattice min eigenvalue at 75 "
      "%% %.4f N/mm\n",
      ecr, seconds, lattice.min_eigenvalue);
  // References (docs/prism-bifurcation.md):
  //  * the same analysis on refined(2) (18 x 18 x 22, 24 909 DOFs; `prism_bifurcation critical
  //    prism 2`) crosses at 0.3707; a resolved structural mode converges from above as the mesh
  //    stiffens less, so the paper mesh must lie above it and within the halving difference
  //    of a first-order scheme: 0.3707 < e_cr < 0.3707 + 0.02;
  //  * the continuum short-wave (Biot surface) limit for incompressible Mooney-Rivlin in
  //    uniaxial compression, stretch 0.4437 = strain 0.556, independent of C01/C10; a finite
  //    block between lubricated platens bifurcates before it (Goriely, Vandiver & Destrade 2008).
  CHECK(ecr > 0.3707);
  CHECK(ecr < 0.3707 + 0.02);
  CHECK(ecr < 0.556);
  CHECK(lattice.min_eigenvalue > 0.0);
}

TEST_CASE(
    "the frictionless prism's static path follows the homogeneous closed form through its "
    "bifurcations to 70 %",
    "[fe_static][walls][long]") {
  // The prism of the previous test between frictionless walls (every node a slave, as in
  // specimens::build), platen at 1 mm/ms, states every 5 %: past 38.5 % the tangent is
  // indefinite with up to 87 negative eigenvalues, and the path must still be the exact
  // homogeneous equilibrium. Tolerance: on the homogeneous state Newton leaves <= 1e-10 in P;
  // at 55 % (among the densest crossings) Newton lands on a neighbouring equilibrium of a
  // bifurcated branch 1.5e-5 below it and returns to the homogeneous one by 60 %, so 1e-4.
  // (Which near-singular steps a run meets depends on its loading history: the specimen's
  // ramped run, `prism_bifurcation static prism 0.70`, needs the predictor safeguard of
  // static_solver.cpp to get past 57 %; this one reaches 70 % with or without it.)
  const double side = 12.5 * std::sqrt(std::numbers::pi), H = 18.0;
  const auto law = bifurcation_law();
  Model m;
  auto blk = add_block(m.nodes(), {.nx = 9, .ny = 9, .nz = 11, .lx = side, .ly = side, .lz = H});
  m.add_hexes("rubber", blk.hexes, law, 1.02e-3);
  const NodeSet all = nodes_of(blk.hexes);
  RigidWall::Options bottom{.point = {0, 0, 0}, .normal = {0, 0, 1}, .friction = 0.0};
  RigidWall::Options top{.point = {0, 0, H},
                         .normal = {0, 0, -1},
                         .friction = 0.0,
                         .motion = RigidWall::Motion::prescribed_velocity,
                         .velocity = 1.0};
  m.add_constraint(std::make_unique<RigidWall>("support", bottom, all));
  auto& platen = m.add_constraint(std::make_unique<RigidWall>("platen", top, all));
  StaticOptions opt;
  opt.t_end = 0.7 * H;
  opt.output_dt = 0.05 * H;
  opt.max_newton_iterations = 200;
  double worst = 0.0, last = 0.0;
  const auto stats = solve_static_path(m, opt, [&](Model&, const StaticState& s) {
    if (s.time() == 0.0) return;
    const double e = s.time() / H;
    const double P = s.wall_force(platen) / (side * side);
    const double Pc =
        -calib::models::homogeneous_compressible(calib::models::Mode::uniaxial, law, 1.0 - e).P;
    worst = std::max(worst, std::abs(P / Pc - 1));
    last = e;
    std::printf("[frictionless prism] strain %.2f: %.6f MPa, closed form %.6f, rel %.1e\n", e, P,
                Pc, P / Pc - 1);
  });
  std::printf(
      "[frictionless prism] to strain %.3f: worst rel err %.2e; %d steps, %d cut, %d Newton\n",
      last, worst, stats.steps, stats.failed_steps, stats.newton_iterations);
  CHECK(last == Approx(0.7));
  CHECK(worst < 1e-4);
}
