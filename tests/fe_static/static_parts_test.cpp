// The pieces of the static path on real models: the coloured FD tangent against a directional
// derivative of the residual, the colouring itself, the custom SUNLinearSolver against Eigen's
// direct solve (both factorisations, and the LDLT fallback), and stick contact on rigid walls
// against the same block with the contact face bonded by boundary conditions.
#include "static_test_util.hpp"

#include "calib/fe/cable.hpp"
#include "calib/fe/rigid_wall.hpp"
#include "calib/fe/static/cholmod_linear_solver.hpp"
#include "calib/fe/static/static_system.hpp"

#include <Eigen/SparseLU>
#include <catch2/catch.hpp>

#include <random>

using namespace calib::fe;
using namespace calib::fe::test;

namespace {

// A distorted block with cords on the diagonals of its top layer, stretched 20 % (not an
// equilibrium state: the tangent is checked anywhere).
struct Fixture {
  Model model;
  UniaxialBlock b;
  Eigen::VectorXd u;
  explicit Fixture(bool cords) {
    const BlockSpec spec{.nx = 5, .ny = 3, .nz = 2, .lx = 5.0, .ly = 3.0, .lz = 2.0};
    b = make_uniaxial(
        model, spec, [](double) { return 1.0; }, kRubber, 0.1);
    if (cords) {
      auto c =
          std::make_unique<CableSet>("cords", calib::models::CableLaw<double>{300.0, 0.2}, 1.1e-3);
      add_diagonal_cords(*c, model.nodes(), {.ni = spec.nx + 1, .nj = spec.ny + 1, .k = 1},
                         [&](int i, int j) { return b.blk.node(i, j, spec.nz); });
      model.add_set(std::move(c));
    }
  }
};

Eigen::VectorXd stretched_state(StaticSystem& sys, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-0.02, 0.02);
  Eigen::VectorXd u(sys.size());
  for (long k = 0; k < sys.size(); ++k) {
    const Index n = sys.node_of_dof(k);
    const int d = static_cast<int>(k % 3);
    const double X = sys.model().nodes().X[d][n];
    u[k] = (d == 0 ? 0.2 * X : -0.08 * X) + U(rng);
  }
  return u;
}

}  // namespace

TEST_CASE("coloured FD tangent equals the directional derivative of the residual",
          "[fe_static][tangent]") {
  for (bool cords : {false, true}) {
    Fixture fx(cords);
    StaticSystem sys(fx.model, StaticOptions{});
    // Distance-2 colouring of a structured hex grid needs 27 colours (a 3x3x3 node cube is
    // pairwise within distance 2); the diagonal cords add couplings, so more are allowed.
    if (!cords) CHECK(sys.colors() == 27);
    const Eigen::VectorXd u = stretched_state(sys, 3);
    REQUIRE(sys.assemble_tangent(u));
    std::mt19937 rng(11);
    std::normal_distribution<double> N01;
    double worst = 0.0;
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd v(sys.size());
      for (long k = 0; k < sys.size(); ++k) v[k] = sys.constrained()[k] ? 0.0 : N01(rng);
      const double eps = 1e-6 / v.lpNorm<Eigen::Infinity>();
      Eigen::VectorXd gp, gm;
      REQUIRE(sys.net_force(u + eps * v, gp));
      REQUIRE(sys.net_force(u - eps * v, gm));
      const Eigen::VectorXd dd = (gp - gm) / (2 * eps);
      const Eigen::VectorXd Kv = sys.matrix() * v;
      double err = 0.0, scale = 0.0;
      for (long k = 0; k < sys.size(); ++k) {
        if (sys.constrained()[k]) continue;
        err = std::max(err, std::abs(Kv[k] - dd[k]));
        scale = std::max(scale, std::abs(dd[k]));
      }
      worst = std::max(worst, err / scale);
    }
    std::printf("[tangent] %s: %d colours, %ld dofs, max |K v - dg/du v| / max|dg/du v| = %.2e\n",
                cords ? "hexes + cords" : "hexes", sys.colors(), sys.size(), worst);
    CHECK(worst < 1e-6);
    // Symmetric by construction (and it should be: the forces are an energy gradient).
    const Eigen::SparseMatrix<double> K = sys.matrix();
    CHECK((K - Eigen::SparseMatrix<double>(K.transpose())).norm() <= 1e-14 * K.norm());
  }
}

TEST_CASE("the custom SUNLinearSolver reproduces Eigen's direct solve", "[fe_static][linsol]") {
  Fixture fx(true);
  StaticSystem sys(fx.model, StaticOptions{});
  REQUIRE(sys.assemble_tangent(Eigen::VectorXd::Zero(sys.size())));  // reference state: SPD
  const Eigen::SparseMatrix<double>& K = sys.matrix();
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(K);
  REQUIRE(lu.info() == Eigen::Success);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(sys.size(), -1.0, 2.0);
  const Eigen::VectorXd xref = lu.solve(b);

  for (auto kind :
       {StaticFactorization::cholmod_supernodal, StaticFactorization::simplicial_ldlt}) {
    auto ctx = calib::fe::sundials::make_context();
    CholmodLinearSolver ls(ctx.get(), &K, kind);
    SUNLinearSolver S = ls.get();
    REQUIRE(SUNLinSolGetType(S) == SUNLINEARSOLVER_DIRECT);
    REQUIRE(SUNLinSolInitialize(S) == SUNLS_SUCCESS);
    REQUIRE(SUNLinSolSetup(S, ls.shell_matrix()) == SUNLS_SUCCESS);
    auto x = calib::fe::sundials::make_serial_vector(sys.size(), ctx.get());
    auto bb = calib::fe::sundials::make_serial_vector(sys.size(), ctx.get());
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(bb.get()), sys.size()) = b;
    REQUIRE(SUNLinSolSolve(S, ls.shell_matrix(), x.get(), bb.get(), 0.0) == SUNLS_SUCCESS);
    const Eigen::VectorXd xs = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x.get()), sys.size());
    const double err = (xs - xref).norm() / xref.norm();
    std::printf("[linsol] %s: |x - x_SparseLU| / |x| = %.2e (LDLT fallback: %d)\n",
                kind == StaticFactorization::cholmod_supernodal ? "CHOLMOD supernodal LLT"
                                                                : "Eigen SimplicialLDLT",
                err, ls.stats().ldlt_fallback);
    CHECK(err < 1e-10);
    CHECK(!ls.stats().ldlt_fallback);
    CHECK(ls.stats().symbolic == 1);
    // Refactorisation reuses the symbolic analysis.
    REQUIRE(SUNLinSolSetup(S, ls.shell_matrix()) == SUNLS_SUCCESS);
    CHECK(ls.stats().symbolic == 1);
    CHECK(ls.stats().numeric == 2);
  }

  // Indefinite matrix (K - sigma I with sigma between eigenvalues): LLT fails, LDLT solves it.
  Eigen::SparseMatrix<double> I(sys.size(), sys.size());
  I.setIdentity();
  const double sigma = 0.5 * K.diagonal().minCoeff();
  Eigen::SparseMatrix<double> A = K - sigma * I;
  auto ctx = calib::fe::sundials::make_context();
  CholmodLinearSolver ls(ctx.get(), &A, StaticFactorization::cholmod_supernodal);
  REQUIRE(ls.factorize());
  CHECK(ls.stats().ldlt_fallback);
  Eigen::VectorXd xa;
  REQUIRE(ls.solve(b, xa));
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lua(A);
  const double erra = (xa - lua.solve(b)).norm() / xa.norm();
  std::printf("[linsol] indefinite K - sigma I: LDLT fallback, |x - x_SparseLU| / |x| = %.2e\n",
              erra);
  CHECK(erra < 1e-8);
}

TEST_CASE("stick contact on rigid walls equals the face bonded by boundary conditions",
          "[fe_static][walls]") {
  // Compression of a 4 x 4 x 2 block by 20 % between a fixed wall at z = 0 and a platen moving
  // down at 1 mm/ms for 0.4 ms: with stick contact every face node is tied, which is the same
  // problem as bonding the faces with BCs (bottom fixed, top prescribed in z, fixed in x, y).
  const BlockSpec spec{.nx = 4, .ny = 4, .nz = 2, .lx = 4.0, .ly = 4.0, .lz = 2.0};
  double F_wall = 0.0, F_bc = 0.0;
  std::size_t contacts = 0;
  {
    Model m;
    auto blk = add_block(m.nodes(), spec);
    m.add_hexes("rubber", blk.hexes, kRubber, 1.02e-3);
    RigidWall::Options bottom{.point = {0, 0, 0}, .normal = {0, 0, 1}, .friction = 0.778};
    RigidWall::Options top{.point = {0, 0, spec.lz},
                           .normal = {0, 0, -1},
                           .friction = 0.778,
                           .motion = RigidWall::Motion::prescribed_velocity,
                           .velocity = 1.0};
    m.add_constraint(std::make_unique<RigidWall>("anvil", bottom, blk.face(Face::zmin)));
    auto& platen =
        m.add_constraint(std::make_unique<RigidWall>("platen", top, blk.face(Face::zmax)));
    StaticOptions opt;
    opt.t_end = 0.4;
    opt.output_dt = 0.1;
    solve_static_path(m, opt, [&](Model&, const StaticState& s) {
      F_wall = s.wall_force(platen);
      contacts = s.wall_contact_count(platen);
    });
  }
  {
    Model m;
    auto blk = add_block(m.nodes(), spec);
    m.add_hexes("rubber", blk.hexes, kRubber, 1.02e-3);
    m.bc().fix(blk.face(Face::zmin), kDofAll);
    m.bc().fix(blk.face(Face::zmax), kDofX | kDofY);
    const NodeSet topn = blk.face(Face::zmax);
    m.bc().prescribe_velocity(topn, 2, [](double) { return -1.0; });
    StaticOptions opt;
    opt.t_end = 0.4;
    opt.output_dt = 0.1;
    solve_static_path(m, opt, [&](Model&, const StaticState& s) { F_bc = -s.reaction(topn)[2]; });
  }
  std::printf(
      "[walls] platen force %.9g N (%zu nodes tied), bonded-BC force %.9g N, rel diff %.2e\n",
      F_wall, contacts, F_bc, std::abs(F_wall / F_bc - 1));
  CHECK(contacts == 25);
  CHECK(F_wall > 0);
  CHECK(F_wall == Approx(F_bc).epsilon(1e-8));
}
