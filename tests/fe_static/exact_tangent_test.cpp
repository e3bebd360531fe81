// The assembled exact tangent of the static path (StaticTangent::exact: closed-form hex and cable
// stiffnesses, embedded nodes eliminated as T^T K T) against the coloured central-difference
// tangent of the whole residual (StaticTangent::finite_difference), on small specimen-like
// models: a distorted rubber block with shared-node diagonal cords on several layers, the same
// block with embedded cords at 18.43 deg, and a model with a force set the static path does not
// know (its part stays FD). Then a full static path with both tangents: same end force. Every
// measured number is printed.
#include "static_test_util.hpp"

#include "calib/fe/cable.hpp"
#include "calib/fe/embedded.hpp"
#include "calib/fe/static/static_system.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace calib::fe;
using namespace calib::fe::test;

namespace {

enum class Cords { none, shared, embedded, foreign };

// Wraps a CableSet under another type: a set the static path has no closed form for.
class ForeignCables final : public ForceSet {
 public:
  explicit ForeignCables(std::unique_ptr<CableSet> c) : c_(std::move(c)) {}
  std::string name() const override { return "foreign"; }
  void add_mass(std::vector<double>& m) const override { c_->add_mass(m); }
  void add_forces(Nodes& n, double t, double dt, EnergyIncrement& de) override {
    c_->add_forces(n, t, dt, de);
  }
  double stable_dt(const Nodes& n) const override { return c_->stable_dt(n); }
  const CableSet& cables() const { return *c_; }

 private:
  std::unique_ptr<CableSet> c_;
};

struct SpecimenLike {
  Model model;
  UniaxialBlock b;
  int cables = 0;
  StaticOptions opt;
};

// 6 x 3 x 3 block (2.5 x 2.5 x 1.67 mm cells, the paper's element), distorted; cords on the
// three upper node layers along (i, j) -> (i + 3, j + 1) (18.43 deg, shared nodes) or embedded
// straight cords at the same angle between the node layers.
void build(SpecimenLike& s, Cords cords, const RubberLaw& law = kRubber) {
  const BlockSpec spec{.nx = 6, .ny = 3, .nz = 3, .lx = 15.0, .ly = 7.5, .lz = 5.0};
  s.b = make_uniaxial(
      s.model, spec, [](double) { return 2.0; }, law, 0.25);
  const calib::models::CableLaw<double> law_c{250.0, 3.0};
  auto c = std::make_unique<CableSet>("cords", law_c, 6.8e-4);
  if (cords == Cords::shared || cords == Cords::foreign) {
    for (int k = 1; k <= spec.nz; ++k)
      s.cables += static_cast<int>(
          add_diagonal_cords(*c, s.model.nodes(), {.ni = spec.nx + 1, .nj = spec.ny + 1, .k = 3},
                             [&](int i, int j) { return s.b.blk.node(i, j, k); }));
    if (cords == Cords::shared) {
      s.model.add_set(std::move(c));
    } else {
      s.model.add_set(std::make_unique<ForeignCables>(std::move(c)));
      // Element graph of the foreign set for the pattern and the colouring.
      s.opt.element_graph = [](const ForceSet& fs, std::vector<std::vector<Index>>& lists) {
        const auto* f = dynamic_cast<const ForeignCables*>(&fs);
        if (!f) return false;
        for (std::size_t e = 0; e < f->cables().size(); ++e)
          lists.push_back({f->cables().node1(e), f->cables().node2(e)});
        return true;
      };
    }
  } else if (cords == Cords::embedded) {
    StraightCordLayout lay{.lo = {0, 0, 0},
                           .hi = {spec.lx, spec.ly, spec.lz},
                           .angle = std::atan(1.0 / 3.0),
                           .spacing = 2.0,
                           .phase = 0.3,
                           .z = {0.9, 2.6, 4.1},
                           .node_spacing = 1.3};
    auto sc = make_straight_cords(s.model.nodes(), *c, lay);
    s.cables = static_cast<int>(sc.cable_count);
    std::vector<Index> conn;
    for (const Hex& h : s.b.blk.hexes) conn.insert(conn.end(), h.begin(), h.end());
    auto tie = std::make_unique<EmbeddedCords>(s.model.nodes(), conn, sc.nodes);
    tie->couple(*c);
    s.model.add_set(std::move(c));
    s.model.add_constraint(std::move(tie));
  }
}

// Stretched 25 % along x (the cords at 18 deg are taut), lateral contraction, random noise.
Eigen::VectorXd stretched(StaticSystem& sys, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-0.03, 0.03);
  Eigen::VectorXd u(sys.size());
  for (long k = 0; k < sys.size(); ++k) {
    const int d = static_cast<int>(k % 3);
    const double X = sys.model().nodes().X[d][sys.node_of_dof(k)];
    u[k] = (d == 0 ? 0.25 * X : -0.1 * X) + U(rng);
  }
  return u;
}

struct Compare {
  double rel = 0.0;         // |K_exact - K_fd|_F / |K_fd|_F
  long fd_evals_exact = 0;  // residual evaluations inside the exact assembly
  long fd_evals_fd = 0;
  double t_exact = 0.0, t_fd = 0.0;
  int taut = 0;
};

Compare compare(Cords cords, const RubberLaw& law = kRubber) {
  Compare r;
  SpecimenLike s;
  build(s, cords, law);
  StaticOptions fo = s.opt, eo = s.opt;
  fo.tangent = StaticTangent::finite_difference;
  eo.tangent = StaticTangent::exact;
  // Both systems read x0 = nodes.x (the reference) at construction.
  StaticSystem fd(s.model, fo);
  StaticSystem ex(s.model, eo);
  REQUIRE(ex.size() == fd.size());
  const Eigen::VectorXd u = stretched(fd, 17);
  REQUIRE(fd.assemble_tangent(u));
  const Eigen::SparseMatrix<double> Kfd = fd.matrix();
  REQUIRE(ex.assemble_tangent(u));
  const Eigen::SparseMatrix<double> Kex = ex.matrix();
  r.rel = (Kex - Kfd).norm() / Kfd.norm();
  r.fd_evals_exact = ex.counters().tangent_residual_evaluations;
  r.fd_evals_fd = fd.counters().tangent_residual_evaluations;
  r.t_exact = ex.counters().tangent_seconds;
  r.t_fd = fd.counters().tangent_seconds;
  Eigen::VectorXd g;
  REQUIRE(ex.net_force(u, g));
  for (const auto& set : s.model.sets()) {
    const CableSet* c = dynamic_cast<const CableSet*>(set.get());
    if (const auto* f = dynamic_cast<const ForeignCables*>(set.get())) c = &f->cables();
    if (c)
      for (double F : c->forces()) r.taut += F > 0;
  }
  return r;
}

}  // namespace

TEST_CASE("exact assembled tangent equals the coloured FD tangent (shared-node and embedded cords)",
          "[fe_static][tangent][exact]") {
  struct Case {
    const char* name;
    Cords cords;
    RubberLaw law;
  };
  const Case cases[] = {{"hexes only, MAT_027", Cords::none, kRubber},
                        {"hexes only, split", Cords::none,
                         calib::models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495)},
                        {"shared-node cords", Cords::shared, kRubber},
                        {"embedded cords", Cords::embedded, kRubber},
                        {"foreign cord set (FD part)", Cords::foreign, kRubber}};
  for (const Case& c : cases) {
    const Compare r = compare(c.cords, c.law);
    std::printf(
        "[exact tangent] %-27s |K_exact - K_fd|_F / |K_fd|_F = %.2e; %d taut cables; residual "
        "evaluations "
        "in the tangent: exact %ld, FD %ld; assembly %.1f ms vs %.1f ms\n",
        c.name, r.rel, r.taut, r.fd_evals_exact, r.fd_evals_fd, 1e3 * r.t_exact, 1e3 * r.t_fd);
    CHECK(r.rel <= 1e-6);
    if (c.cords != Cords::none) CHECK(r.taut > 10);
    if (c.cords == Cords::foreign)
      CHECK(r.fd_evals_exact > 0);
    else
      CHECK(r.fd_evals_exact == 0);
  }
}

TEST_CASE("static path with the exact and the FD tangent: same end force",
          "[fe_static][tangent][exact]") {
  // The specimen-like block with shared-node cords pulled to 30 % strain in 6 output steps.
  for (Cords cords : {Cords::shared, Cords::embedded}) {
    double F[2] = {0, 0};
    StaticStats st[2];
    for (int k = 0; k < 2; ++k) {
      SpecimenLike s;
      build(s, cords);
      s.opt.t_end = 0.3 * 15.0 / 2.0;  // 30 % at 2 mm/ms
      s.opt.output_dt = s.opt.t_end / 6;
      s.opt.tangent = k == 0 ? StaticTangent::exact : StaticTangent::finite_difference;
      st[k] = solve_static_path(s.model, s.opt, [&](Model&, const StaticState& state) {
        F[k] = state.reaction(s.b.end)[0];
      });
    }
    const double rel = std::abs(F[0] - F[1]) / std::abs(F[1]);
    std::printf(
        "[exact tangent] static path, %s cords, to 30 %%: end force %.12g N (exact) vs %.12g N "
        "(FD), rel diff %.1e; "
        "steps %d / %d, Newton %d / %d, tangent residual evaluations %d / %d, tangent %.3f s / "
        "%.3f s\n",
        cords == Cords::shared ? "shared" : "embedded", F[0], F[1], rel, st[0].steps, st[1].steps,
        st[0].newton_iterations, st[1].newton_iterations, st[0].tangent_residual_evaluations,
        st[1].tangent_residual_evaluations, st[0].tangent_seconds, st[1].tangent_seconds);
    for (int k = 0; k < 2; ++k) {
      std::printf("  %s: %d cut;", k == 0 ? "exact" : "FD", st[k].failed_steps);
      for (const auto& si : st[k].step_info) {
        std::printf(" t %.3f: %d it [", si.t, si.newton_iterations);
        for (double r : si.iterate_residuals) std::printf(" %.0e", r);
        std::printf("]");
      }
      std::printf("\n");
    }
    CHECK(F[0] > 0);
    CHECK(rel <= 1e-8);
    CHECK(st[0].tangent_residual_evaluations == 0);
    CHECK(st[1].tangent_residual_evaluations > 0);
  }
}
