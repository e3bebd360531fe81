// Every failure check must stop the run with a SimulationFailure that names what failed.
#include "calib/fe/model.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace calib::fe;
using calib::models::MooneyRivlin027;

namespace {

// A force set that pushes on a node without reporting the work: the energy balance must flag it.
class LeakySet final : public ForceSet {
 public:
  explicit LeakySet(Index n) : n_(n) {}
  std::string name() const override { return "leaky"; }
  void add_mass(std::vector<double>&) const override {}
  void add_forces(Nodes& nodes, double, double, EnergyIncrement&) override {
    nodes.f[0][n_] += 50.0;
  }
  double stable_dt(const Nodes&) const override { return 1e300; }

 private:
  Index n_;
};

struct Cube {
  Model model;
  Block blk;
  explicit Cube(ModelOptions opt = {}, MooneyRivlin027<double> law = {0.5, 4.2, 0.495})
      : model(opt) {
    blk = add_block(model.nodes(), {.nx = 2, .ny = 2, .nz = 2, .lx = 2, .ly = 2, .lz = 2});
    model.add_hexes("rubber", blk.hexes, law, 1.02e-3);
  }
};

template <class Fn> SimulationFailure catch_failure(Fn&& fn) {
  try {
    fn();
  } catch (const SimulationFailure& f) {
    return f;
  }
  FAIL("no SimulationFailure thrown");
  throw;  // unreachable
}

}  // namespace

TEST_CASE("an inverted element stops the run naming the element and time", "[model][failure]") {
  Cube c;
  const Index corner = c.blk.node(2, 2, 2);  // corner of element 7 only
  c.model.nodes().v[0][corner] = -5e3;       // crosses the element within a few steps
  const auto f = catch_failure([&] { c.model.run(0.1); });
  CHECK(f.kind() == SimulationFailure::Kind::negative_jacobian);
  CHECK(f.entity() == 7);
  CHECK(f.time() > 0.0);
  CHECK(std::string(f.what()).find("element 7") != std::string::npos);
}

TEST_CASE("non-finite forces stop the run naming a node", "[model][failure]") {
  Cube c({}, {std::numeric_limits<double>::quiet_NaN(), 4.2, 0.495});
  c.model.nodes().v[2][c.blk.node(1, 1, 2)] = 1.0;
  const auto f = catch_failure([&] { c.model.run(0.1); });
  CHECK(f.kind() == SimulationFailure::Kind::not_finite);
  CHECK(f.entity() >= 0);
  CHECK(std::string(f.what()).find("node") != std::string::npos);
}

TEST_CASE("a time step below the limit stops the run naming the controlling element",
          "[model][failure]") {
  ModelOptions opt;
  opt.dt_min = 1.0;  // ms, far above the stable step of 1 mm rubber hexes (~1 us)
  Cube c(opt);
  const auto f = catch_failure([&] { c.model.run(0.1); });
  CHECK(f.kind() == SimulationFailure::Kind::time_step_too_small);
  CHECK(std::string(f.what()).find("element") != std::string::npos);
}

TEST_CASE("unaccounted work breaks the energy balance and stops the run", "[model][failure]") {
  Cube c;
  c.model.add_set(std::make_unique<LeakySet>(c.blk.node(2, 1, 1)));
  c.model.nodes().v[2][c.blk.node(1, 1, 2)] = 1.0;
  const auto f = catch_failure([&] { c.model.run(1.0); });
  CHECK(f.kind() == SimulationFailure::Kind::energy_balance);
  CHECK(f.time() > 0.0);
}

TEST_CASE("reaction forces balance the internal force of a statically held block", "[model]") {
  // Block pre-stretched 10 % in x and held: support reactions on the two x faces must be equal
  // and opposite and equal to the closed-form force at the first cycle (no motion yet).
  Model model;
  auto blk = add_block(model.nodes(), {.nx = 2, .ny = 1, .nz = 1, .lx = 2, .ly = 1, .lz = 1});
  for (std::size_t i = 0; i < model.nodes().size(); ++i) model.nodes().x[0][i] *= 1.1;
  const MooneyRivlin027<double> law{0.5, 4.2, 0.495};
  model.add_hexes("rubber", blk.hexes, law, 1.02e-3);
  model.bc().fix(blk.all_nodes(), kDofAll);  // uniaxial strain, everything held
  model.step();
  const auto F = calib::models::diag_stretch(1.1, 1.0, 1.0);
  const double P11 =
      law.cauchy(F)(0, 0) * 1.0 / 1.1 * 1.1;  // J sigma F^-T: J = 1.1, F^-T_11 = 1/1.1
  const auto r1 = model.reaction(blk.face(Face::xmax)), r0 = model.reaction(blk.face(Face::xmin));
  CHECK(r1[0] == Approx(P11 * 1.0).epsilon(1e-10));
  CHECK(r0[0] == Approx(-P11 * 1.0).epsilon(1e-10));
}

TEST_CASE("run() lands on t_end and calls back at the output times", "[model]") {
  Cube c;
  c.model.nodes().v[2][c.blk.node(1, 1, 2)] = 1.0;
  std::vector<double> times;
  const auto st =
      c.model.run(0.0131, Output::every_time(0.002), [&](Model& m) { times.push_back(m.time()); });
  CHECK(c.model.time() == Approx(0.0131).epsilon(1e-14));
  CHECK(st.steps == c.model.steps());
  REQUIRE(times.size() == 8);  // start, 6 outputs (first cycle at or after 0.002 k), end
  CHECK(times.front() == 0.0);
  for (std::size_t k = 1; k + 1 < times.size(); ++k) {
    CHECK(times[k] >= 0.002 * k);
    CHECK(times[k] < 0.002 * k + st.dt_first * 1.01);
  }
  CHECK(st.dt_smallest > 0.5 * st.dt_first);  // the shortened last step is not counted
}
