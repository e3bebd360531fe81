// Benchmark of the static path on a 34 x 9 x 6 hex block (2 450 nodes, 7 350 DOFs, about the
// tension_x mesh) stretched to 40 % in 10 load steps: time per tangent assembly (coloured
// central differences), per symbolic and numeric factorisation, per Newton iteration, and
// the total; CHOLMOD supernodal LLT vs Eigen SimplicialLDLT, full vs modified Newton.
// Exit status 1 if a run fails or the answers differ by more than 1e-6.
#include "calib/fe/model.hpp"
#include "calib/fe/static/static_solver.hpp"

#include <cmath>
#include <cstdio>

using namespace calib::fe;

namespace {
struct Out {
  double F = 0.0;
  StaticStats st;
};

Out run(StaticFactorization f, int msbset) {
  Model model;
  const BlockSpec spec{.nx = 34, .ny = 9, .nz = 6, .lx = 85.0, .ly = 22.5, .lz = 15.0};
  auto blk = add_block(model.nodes(), spec);
  model.add_hexes("rubber", blk.hexes, calib::models::MooneyRivlin027<double>{0.5, 4.2, 0.495},
                  1.02e-3);
  model.bc().fix(blk.face(Face::xmin), kDofX);
  model.bc().fix(blk.face(Face::ymin), kDofY);
  model.bc().fix(blk.face(Face::zmin), kDofZ);
  const NodeSet end = blk.face(Face::xmax);
  model.bc().prescribe_velocity(end, 0, [v = 0.4 * spec.lx](double) { return v; });
  StaticOptions opt;
  opt.t_end = 1.0;
  opt.output_dt = 0.1;
  opt.factorization = f;
  opt.max_setup_calls = msbset;
  Out o;
  o.st = solve_static_path(model, opt,
                           [&](Model&, const StaticState& s) { o.F = s.reaction(end)[0]; });
  return o;
}
}  // namespace

int main() {
  int status = 0;
  double Fref = 0.0;
  struct Case {
    const char* name;
    StaticFactorization f;
    int msbset;
  };
  for (const Case& c :
       {Case{"CHOLMOD supernodal LLT, full Newton", StaticFactorization::cholmod_supernodal, 1},
        Case{"Eigen SimplicialLDLT,   full Newton", StaticFactorization::simplicial_ldlt, 1},
        Case{"CHOLMOD supernodal LLT, modified Newton (msbset 10)",
             StaticFactorization::cholmod_supernodal, 10}}) {
    Out o;
    try {
      o = run(c.f, c.msbset);
    } catch (const std::exception& e) {
      std::printf("%s: FAILED: %s\n", c.name, e.what());
      status = 1;
      continue;
    }
    const auto& s = o.st;
    if (Fref == 0.0) Fref = o.F;
    const double dF = std::abs(o.F / Fref - 1.0);
    if (!(dF < 1e-6)) status = 1;
    const int ntan = std::max(1, s.tangent_assemblies), nfac = std::max(1, s.factorizations);
    std::printf(
        "%s\n  dofs %ld (free %ld), colours %d (%d residuals per tangent), steps %d (cuts %d), "
        "Newton iterations %d\n",
        c.name, s.free_dofs + s.constrained_dofs, s.free_dofs, s.colors, 6 * s.colors, s.steps,
        s.failed_steps, s.newton_iterations);
    std::printf(
        "  tangent assembly: %d x %.1f ms; symbolic: %d x %.1f ms; numeric factorisation: %d x "
        "%.1f ms; solves: %.2f ms total\n",
        s.tangent_assemblies, 1e3 * s.tangent_seconds / ntan, s.symbolic_analyses,
        1e3 * s.symbolic_seconds / std::max(1, s.symbolic_analyses), s.factorizations,
        1e3 * s.numeric_seconds / nfac, 1e3 * s.solve_seconds);
    std::printf(
        "  residual evaluations %d (%.3f ms each); per Newton iteration %.1f ms; total %.2f s; end "
        "force %.6f N (rel diff %.1e)\n",
        s.residual_evaluations, 1e3 * s.residual_seconds / std::max(1, s.residual_evaluations),
        1e3 * s.wall_seconds / std::max(1, s.newton_iterations), s.wall_seconds, o.F, dF);
  }
  return status;
}
