// Benchmark of the static path's per-iteration pieces on the real specimen models (tension_x,
// tension_y, compression_prism of specimens::build, Table 1 material): exact vs coloured-FD
// tangent assembly, and the sparse Cholesky of that tangent with the fill-reducing orderings
// CHOLMOD offers (its default AMD/METIS choice, AMD, METIS, NESDIS) and the simplicial LLT.
// CPU seconds (this process), so a loaded machine shows the cost, not the wait. LABEL bench.
#include "calib/fe/static/static_system.hpp"
#include "specimens/specimen.hpp"
#include "synthetic/synthetic.hpp"

#include <Eigen/CholmodSupport>

#include <cstdio>
#include <ctime>

using namespace calib;

namespace {
double cpu() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

template <class Solver>
void time_factor(const char* name, Solver& s, const Eigen::SparseMatrix<double>& K, int reps) {
  double t0 = cpu();
  s.analyzePattern(K);
  const double ta = cpu() - t0;
  t0 = cpu();
  for (int r = 0; r < reps; ++r) s.factorize(K);
  const double tf = (cpu() - t0) / reps;
  Eigen::VectorXd b = Eigen::VectorXd::Ones(K.rows()), x;
  t0 = cpu();
  for (int r = 0; r < reps; ++r) x = s.solve(b);
  const double ts = (cpu() - t0) / reps;
  const double res = (K * x - b).norm() / b.norm();
  std::printf(
      "  %-34s analyse %6.1f ms, factor %6.1f ms, solve %5.2f ms, nnz(L) %9.0f, flops %.2e, ok %d, "
      "|Kx-b|/|b| %.0e\n",
      name, 1e3 * ta, 1e3 * tf, 1e3 * ts, s.cholmod().lnz, s.cholmod().fl,
      s.info() == Eigen::Success, res);
}
}  // namespace

int main() {
  using SpMat = Eigen::SparseMatrix<double>;
  for (specimens::Test t : {specimens::Test::tension_x, specimens::Test::tension_y,
                            specimens::Test::compression_prism}) {
    specimens::Built b = specimens::build(specimens::table1_material(), specimens::Setup::fast(t));
    fe::StaticOptions eo, fo;
    fo.tangent = fe::StaticTangent::finite_difference;
    fe::StaticSystem ex(b.model, eo), fd(b.model, fo);
    // A stretched state (5 % along the load axis, lateral contraction): cords taut, no kink.
    Eigen::VectorXd u(ex.size());
    const int ax = b.load_dof;
    for (long k = 0; k < ex.size(); ++k) {
      const int d = static_cast<int>(k % 3);
      const double X = b.model.nodes().X[d][ex.node_of_dof(k)];
      u[k] = (d == ax ? 0.05 : -0.02) * X * (t == specimens::Test::compression_prism ? -1.0 : 1.0);
    }
    // The prism has walls only: tie both platen faces (as stick contact does) so K is SPD.
    for (fe::StaticSystem* sys : {&ex, &fd})
      for (const fe::NodeSet* ns : {&b.support_nodes, &b.load_nodes})
        for (fe::Index i : *ns)
          for (int d = 0; d < 3; ++d) sys->set_constrained(sys->dof(i, d), true);
    const int reps = 5;
    double t0 = cpu();
    for (int r = 0; r < reps; ++r) ex.assemble_tangent(u);
    const double te = (cpu() - t0) / reps;
    t0 = cpu();
    fd.assemble_tangent(u);
    const double tf = cpu() - t0;
    const SpMat K = ex.matrix();
    std::printf(
        "%s: %ld DOFs, nnz %ld, %zu hexes, %zu cables, %d colours; tangent exact %.1f ms, FD %.1f "
        "ms (%ld residuals), "
        "|K_exact - K_fd| / |K_fd| = %.1e\n",
        to_string(t), ex.size(), static_cast<long>(K.nonZeros()), b.rubber->size(),
        b.cords ? b.cords->size() : 0, fd.colors(), 1e3 * te, 1e3 * tf,
        fd.counters().tangent_residual_evaluations, (K - fd.matrix()).norm() / fd.matrix().norm());
    {
      Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> s;
      s.cholmod().print = 0;
      time_factor("supernodal, CHOLMOD default order", s, K, reps);
    }
    {
      Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> s;  // what CholmodLinearSolver uses
      s.cholmod().print = 0;
      s.cholmod().nmethods = 2;
      s.cholmod().method[0].ordering = CHOLMOD_METIS;
      s.cholmod().method[1].ordering = CHOLMOD_AMD;
      time_factor("supernodal, best of METIS / AMD", s, K, reps);
    }
    const struct {
      const char* name;
      int ord;
    } orders[] = {{"supernodal, AMD", CHOLMOD_AMD},
                  {"supernodal, METIS", CHOLMOD_METIS},
                  {"supernodal, NESDIS", CHOLMOD_NESDIS}};
    for (const auto& o : orders) {
      Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> s;
      s.cholmod().print = 0;
      s.cholmod().nmethods = 1;
      s.cholmod().method[0].ordering = o.ord;
      time_factor(o.name, s, K, reps);
    }
    {
      Eigen::CholmodSimplicialLLT<SpMat, Eigen::Lower> s;
      s.cholmod().print = 0;
      time_factor("simplicial LLT, default order", s, K, reps);
    }
  }
  return 0;
}
