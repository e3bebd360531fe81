#include "calib/fe/static/static_solver.hpp"

#include "calib/fe/failure.hpp"
#include "calib/fe/rigid_wall.hpp"
#include "calib/fe/static/cholmod_linear_solver.hpp"
#include "calib/fe/static/static_system.hpp"
#include "calib/fe/static/sundials_raii.hpp"
#include "calib/fe/static/tangent_spectrum.hpp"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace calib::fe {

std::array<double, 3> StaticState::reaction(const NodeSet& nodes) const {
  std::array<double, 3> r{0, 0, 0};
  for (Index i : nodes)
    for (int d = 0; d < 3; ++d) r[d] += R_[d][i];
  return r;
}

double StaticState::wall_force(const RigidWall& wall) const {
  for (const auto& w : walls_)
    if (w.wall == &wall) {
      double f = 0.0;
      for (Index i : w.nodes)
        for (int d = 0; d < 3; ++d) f += R_[d][i] * w.normal[d];
      return f;
    }
  return 0.0;
}

std::size_t StaticState::wall_contact_count(const RigidWall& wall) const {
  for (const auto& w : walls_)
    if (w.wall == &wall) return w.nodes.size();
  return 0;
}

namespace {

using Clock = std::chrono::steady_clock;
using Vec = Eigen::VectorXd;

// One rigid wall under stick contact (every DOF of a touching node tied) or, for a wall with
// friction 0, frictionless contact (only the DOF along the wall's axis-aligned normal tied).
struct StickWall {
  const RigidWall* wall = nullptr;
  std::array<double, 3> n{}, p{};
  int axis = -1;  // frictionless: the normal's axis; -1: stick (all three DOFs)
  std::vector<Index> slaves;
  std::vector<char> tied;                     // per slave
  std::vector<std::array<double, 3>> anchor;  // position when tied
  std::vector<double> d_anchor;               // wall displacement when tied
  std::function<double(double)> velocity;     // along n; empty for a fixed wall

  // Wall displacement along n at pseudo-time t (3-point Gauss panels, as for the BCs).
  double displacement(double t) const {
    if (!velocity || !(t > 0)) return 0.0;
    const int np = std::clamp(static_cast<int>(std::ceil(t / 1e-3)), 8, 4096);
    const double h = t / np;
    const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)},
                 gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    double s = 0.0;
    for (int k = 0; k < np; ++k)
      for (int q = 0; q < 3; ++q) s += 0.5 * h * gw[q] * velocity(h * (k + 0.5 + 0.5 * gx[q]));
    return s;
  }
  double gap(const Nodes& nd, Index i, double d) const {
    double g = -d;
    for (int k = 0; k < 3; ++k) g += (nd.x[k][i] - p[k]) * n[k];
    return g;
  }
};

// DOFs of the 3-2-1 support of a body between frictionless walls (see solve_static_path), or
// none: no frictionless wall, walls of different normals, or a boundary condition already on a
// tangential DOF.
std::vector<long> frictionless_rigid_pins(const StaticSystem& sys,
                                          const std::vector<StickWall>& walls) {
  int axis = -1;
  for (const auto& w : walls) {
    if (w.axis < 0) return {};  // a stick wall holds the body
    if (axis >= 0 && w.axis != axis) return {};
    axis = w.axis;
  }
  if (axis < 0) return {};
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const long N = sys.size();
  for (long k = 0; k < N; ++k)
    if (sys.bc_constrained()[k] && (k % 3 == a1 || k % 3 == a2)) return {};
  // P: the wall slave nearest the centroid of the slaves in the wall plane (the middle of the
  // specimen); Q: the slave farthest from P along a1.
  const auto& X = sys.x0();
  std::vector<Index> cand;
  for (const auto& w : walls)
    for (Index i : w.slaves)
      if (!sys.is_dependent(i)) cand.push_back(i);
  if (cand.empty()) return {};
  double c1 = 0, c2 = 0;
  for (Index i : cand) c1 += X[a1][i], c2 += X[a2][i];
  c1 /= static_cast<double>(cand.size()), c2 /= static_cast<double>(cand.size());
  Index P = cand.front(), Q = cand.front();
  double best = std::numeric_limits<double>::infinity(), far = -1.0;
  for (Index i : cand) {
    const double d = std::hypot(X[a1][i] - c1, X[a2][i] - c2);
    if (d < best) best = d, P = i;
  }
  for (Index i : cand) {
    const double d = std::abs(X[a1][i] - X[a1][P]);
    if (d > far) far = d, Q = i;
  }
  if (!(far > 0)) return {};
  return {sys.dof(P, a1), sys.dof(P, a2), sys.dof(Q, a2)};
}

struct Kin {
  StaticSystem* sys = nullptr;
  Vec u, F;
  double fref = 1.0;
  StaticStepInfo* info = nullptr;
  double free_norm(const Vec& F) const {
    double m = 0.0;
    for (long k = 0; k < F.size(); ++k)
      if (!sys->constrained()[k]) m = std::max(m, std::abs(F[k]));
    return m;
  }
};

// KINSOL system function (KINSOL user guide: KINSysFn; > 0 = recoverable, KINSOL halves the
// step, which is exactly what an inverted element wants).
int kin_residual(N_Vector u, N_Vector f, void* user) {
  auto* k = static_cast<Kin*>(user);
  const long n = N_VGetLength(u);
  k->u = Eigen::Map<const Vec>(N_VGetArrayPointer(u), n);
  if (!k->sys->residual(k->u, k->F)) return 1;
  Eigen::Map<Vec>(N_VGetArrayPointer(f), n) = k->F;
  if (k->info) k->info->residual_history.push_back(k->free_norm(k->F) / k->fref);
  return 0;
}

// KINSOL Jacobian function (KINLsJacFn): the shell matrix J is ignored, the tangent goes into
// the StaticSystem's own sparse matrix, which our SUNLinearSolver factorises in its setup.
int kin_jacobian(N_Vector u, N_Vector, SUNMatrix, void* user, N_Vector, N_Vector) {
  auto* k = static_cast<Kin*>(user);
  const long n = N_VGetLength(u);
  // KINSOL sets up at the accepted iterate uu, whose residual was the last one evaluated
  // (the line search ends on the accepted point; kinsol.c KINLineSearch).
  if (k->info && !k->info->residual_history.empty())
    k->info->iterate_residuals.push_back(k->info->residual_history.back());
  const Vec uu = Eigen::Map<const Vec>(N_VGetArrayPointer(u), n);
  return k->sys->assemble_tangent(uu) ? 0 : 1;
}

void kin_silent(int, const char*, const char*, char*, void*) {}

// The rigid walls of the model as stick (or, friction 0, frictionless) walls of the static
// path; throws SimulationFailure(setup) for a wall the static path cannot hold.
std::vector<StickWall> collect_walls(const Model& model, const StaticSystem& sys) {
  std::vector<StickWall> walls;
  for (const auto& c : model.constraints()) {
    const auto* w = dynamic_cast<const RigidWall*>(c.get());
    if (!w) continue;
    StickWall s;
    s.wall = w;
    s.n = w->options().normal;
    s.p = w->options().point;
    s.slaves = w->slave_nodes();
    s.tied.assign(s.slaves.size(), 0);
    s.anchor.resize(s.slaves.size());
    s.d_anchor.assign(s.slaves.size(), 0.0);
    if (w->options().friction == 0.0) {
      // Frictionless: the tie is DOF-wise only for an axis-aligned wall (the static system's
      // constraints are whole DOFs, static_system.hpp).
      for (int k = 0; k < 3; ++k)
        if (std::abs(std::abs(s.n[k]) - 1.0) < 1e-12) s.axis = k;
      for (int k = 0; k < 3; ++k)
        if (k != s.axis && std::abs(s.n[k]) > 1e-12) s.axis = -2;
      if (s.axis < 0)
        throw SimulationFailure(
            SimulationFailure::Kind::setup, w->name(), -1, 0.0,
            "static path: frictionless wall '" + w->name() + "' must have an axis-aligned normal");
    }
    switch (w->options().motion) {
      case RigidWall::Motion::fixed: break;
      case RigidWall::Motion::prescribed_velocity:
        if (w->options().velocity_of_time)
          s.velocity = w->options().velocity_of_time;
        else {
          const double v = w->options().velocity;
          s.velocity = [v](double) { return v; };
        }
        break;
      case RigidWall::Motion::free_mass:
        throw SimulationFailure(SimulationFailure::Kind::setup, w->name(), -1, 0.0,
                                "static path: free-mass wall '" + w->name() +
                                    "' is an impact, not a quasi-static load");
    }
    for (Index i : s.slaves)
      if (sys.is_dependent(i))
        throw SimulationFailure(
            SimulationFailure::Kind::setup, w->name(), i, 0.0,
            "static path: wall slave node " + std::to_string(i) + " is an embedded node");
    walls.push_back(std::move(s));
  }
  return walls;
}

// The output times: every output_dt below t_end, then t_end.
std::vector<double> output_times(const StaticOptions& opt) {
  std::vector<double> outs;
  if (opt.output_dt > 0)
    for (int k = 1; k * opt.output_dt < opt.t_end * (1 - 1e-12); ++k)
      outs.push_back(k * opt.output_dt);
  outs.push_back(opt.t_end);
  return outs;
}

// The load-stepping path of solve_static_path: the static system, its walls, the KINSOL
// solver and the converged state, with one member per stage of a load step.
class StaticPath {
 public:
  StaticPath(Model& model, const StaticOptions& opt, const StaticCallback& callback);
  StaticStats run();

 private:
  Model& model_;
  const StaticOptions& opt_;
  const StaticCallback& callback_;
  Clock::time_point wall0_;
  StaticSystem sys_;
  Nodes& nd_;
  long N_;
  double tol_gap_;
  std::vector<StickWall> walls_;
  std::vector<long> rigid_pins_;
  // SUNDIALS objects: context first (destroyed last).
  sundials::Context ctx_;
  sundials::Vector u_, uscale_, fscale_;
  CholmodLinearSolver ls_;
  sundials::Kinsol kmem_;
  Kin kin_;
  Vec un_, bc_disp_, g_;
  double tn_ = 0.0;
  bool factor_current_ = false;  // factorisation matches the constrained set and a recent state
  StaticState state_;
  Vec guess_, w_, gp_, gm_, du_;
  int last_flag_ = 0;

  void configure_kinsol();
  void apply_wall_targets(double t);
  void refresh_constrained();
  void start();
  void report(double t, const StaticStepInfo& info);
  bool try_step(double t1, StaticStepInfo& info);
  bool predict();
  bool update_contact(double t1);
  void advance_to(double T, double interval, StaticStats& st, StaticStepInfo& info_last);
};

StaticPath::StaticPath(Model& model, const StaticOptions& opt, const StaticCallback& callback)
    : model_(model),
      opt_(opt),
      callback_(callback),
      wall0_(Clock::now()),
      sys_(model, opt),
      nd_(model.nodes()),
      N_(sys_.size()),
      tol_gap_(opt.contact_gap_tol * sys_.length_scale()),
      walls_(collect_walls(model, sys_)),
      // Frictionless walls leave the rigid motions in their plane free (two translations and
      // the rotation about the normal) unless a boundary condition holds a tangential DOF: the
      // tangent is then singular. Hold them by a statically determinate 3-2-1 support, node P in
      // both tangential directions and node Q in the second one: a free body has zero net
      // tangential force and moment about the normal at equilibrium (no tangential load from a
      // frictionless wall), so these supports carry zero reaction and only fix where the body
      // sits.
      rigid_pins_(frictionless_rigid_pins(sys_, walls_)),
      ctx_(sundials::make_context()),
      u_(sundials::make_serial_vector(N_, ctx_.get())),
      uscale_(sundials::make_serial_vector(N_, ctx_.get())),
      fscale_(sundials::make_serial_vector(N_, ctx_.get())),
      ls_(ctx_.get(), &sys_.matrix(), opt.factorization),
      kmem_(KINCreate(ctx_.get())) {
  N_VConst(1.0 / sys_.length_scale(), uscale_.get());
  N_VConst(1.0, fscale_.get());
  if (!kmem_) throw std::runtime_error("KINCreate failed");
  kin_.sys = &sys_;
  configure_kinsol();
}

void StaticPath::configure_kinsol() {
  void* km = kmem_.get();
  sundials::check(KINInit(km, kin_residual, u_.get()), "KINInit");
  sundials::check(KINSetUserData(km, &kin_), "KINSetUserData");
  sundials::check(KINSetLinearSolver(km, ls_.get(), ls_.shell_matrix()), "KINSetLinearSolver");
  sundials::check(KINSetJacFn(km, kin_jacobian), "KINSetJacFn");
  sundials::check(KINSetFuncNormTol(km, opt_.force_tol), "KINSetFuncNormTol");
  sundials::check(KINSetScaledStepTol(km, 1e-15), "KINSetScaledStepTol");  // stagnation guard
  sundials::check(KINSetNumMaxIters(km, opt_.max_newton_iterations), "KINSetNumMaxIters");
  sundials::check(KINSetMaxSetupCalls(km, std::max(1, opt_.max_setup_calls)),
                  "KINSetMaxSetupCalls");
  // Modified Newton: check progress every iteration and refactor unless the residual dropped
  // by 1 / residual_monitor (default 3x; KINSOL's residual monitoring, KINSetResMonConstValue;
  // its default omega up to 0.9 would accept nearly stalled iterations).
  sundials::check(KINSetMaxSubSetupCalls(km, 1), "KINSetMaxSubSetupCalls");
  sundials::check(KINSetResMonConstValue(km, opt_.residual_monitor), "KINSetResMonConstValue");
  // Newton steps are displacement increments; KINSOL's default cap (1000 ||u||, >= 1 scaled
  // unit) would throttle the first step from u = 0.
  sundials::check(KINSetMaxNewtonStep(km, 1e12), "KINSetMaxNewtonStep");
  sundials::check(KINSetPrintLevel(km, opt_.print_level), "KINSetPrintLevel");
  if (opt_.print_level == 0)
    sundials::check(KINSetErrHandlerFn(km, kin_silent, nullptr), "KINSetErrHandlerFn");
}

// Targets of the tied wall DOFs at pseudo-time t: anchor + the wall's motion since the tie.
void StaticPath::apply_wall_targets(double t) {
  for (auto& w : walls_) {
    const double d = w.displacement(t);
    for (std::size_t s = 0; s < w.slaves.size(); ++s) {
      if (!w.tied[s]) continue;
      const Index i = w.slaves[s];
      for (int k = 0; k < 3; ++k) {
        if (w.axis >= 0 && k != w.axis) continue;  // frictionless: tangential DOFs free
        const long dof = sys_.dof(i, k);
        if (sys_.bc_constrained()[dof]) continue;  // a BC on the same DOF wins
        sys_.target()[dof] = w.anchor[s][k] + (d - w.d_anchor[s]) * w.n[k] - sys_.x0()[k][i];
      }
    }
  }
}

// The constrained set: the BCs, the tied wall DOFs and the rigid pins.
void StaticPath::refresh_constrained() {
  for (long k = 0; k < N_; ++k) sys_.set_constrained(k, sys_.bc_constrained()[k]);
  for (auto& w : walls_)
    for (std::size_t s = 0; s < w.slaves.size(); ++s)
      if (w.tied[s])
        for (int k = 0; k < 3; ++k)
          if (w.axis < 0 || k == w.axis) sys_.set_constrained(sys_.dof(w.slaves[s], k), true);
  for (long k : rigid_pins_) sys_.set_constrained(k, true);
}

// State at t = 0: slaves within the gap tolerance tied, targets set, the first report.
void StaticPath::start() {
  un_ = sys_.current_displacement();
  bc_disp_ = Vec::Zero(N_);
  g_.resize(N_);
  sys_.target() = un_;
  for (auto& w : walls_)
    for (std::size_t s = 0; s < w.slaves.size(); ++s)
      if (w.gap(nd_, w.slaves[s], 0.0) <= tol_gap_) {
        w.tied[s] = 1;
        for (int k = 0; k < 3; ++k) w.anchor[s][k] = nd_.x[k][w.slaves[s]];
        w.d_anchor[s] = 0.0;
      }
  refresh_constrained();
  for (long k = 0; k < N_; ++k)
    if (sys_.bc_constrained()[k]) sys_.target()[k] = un_[k];
  apply_wall_targets(0.0);
  for (int d = 0; d < 3; ++d) state_.R_[d].assign(nd_.size(), 0.0);
  if (!sys_.net_force(un_, g_))
    throw SimulationFailure(SimulationFailure::Kind::setup, "static", -1, 0.0,
                            "static path: invalid initial state");
  // F_ref: the largest |net force| seen so far (reaction-sized once loading starts).
  kin_.fref = g_.lpNorm<Eigen::Infinity>();
  report(0.0, StaticStepInfo{});
  guess_.resize(N_);
  w_.resize(N_);
  gp_.resize(N_);
  gm_.resize(N_);
  du_.resize(N_);
}

// Reactions (the net force on the constrained rows of g_) and wall ties to the callback.
void StaticPath::report(double t, const StaticStepInfo& info) {
  for (int d = 0; d < 3; ++d) std::fill(state_.R_[d].begin(), state_.R_[d].end(), 0.0);
  for (long k = 0; k < N_; ++k)
    if (sys_.constrained()[k]) state_.R_[k % 3][sys_.node_of_dof(k)] = g_[k];
  state_.walls_.clear();
  for (const auto& w : walls_) {
    StaticState::WallTies t;
    t.wall = w.wall;
    t.normal = w.n;
    for (std::size_t s = 0; s < w.slaves.size(); ++s)
      if (w.tied[s]) t.nodes.push_back(w.slaves[s]);
    state_.walls_.push_back(std::move(t));
  }
  state_.t_ = t;
  state_.step_ = info;
  if (callback_) callback_(model_, state_);
}

// Tangent (Euler) predictor of the step whose prescribed increment is w_: K_ff du_f = -K_fc dc,
// with K_fc dc a central directional derivative of g along it (2 residuals), K_ff the last
// factorisation. Updates guess_; false when the first tangent assembly fails.
bool StaticPath::predict() {
  if (sys_.counters().tangent_assemblies == 0 && !sys_.assemble_tangent(un_))
    return false;  // sets the scale
  const double wmax = w_.lpNorm<Eigen::Infinity>();
  if (!(opt_.tangent_predictor && wmax > 0)) return true;
  bool ok = true;
  if (!factor_current_) {
    ok = sys_.assemble_tangent(un_) && ls_.factorize();
    factor_current_ = ok;
  }
  const double eps = sys_.fd_step() / wmax;
  ok = ok && sys_.net_force(un_ + eps * w_, gp_) && sys_.net_force(un_ - eps * w_, gm_);
  if (!ok) return true;
  Vec rhs = -(gp_ - gm_) / (2 * eps);
  for (long k = 0; k < N_; ++k)
    if (sys_.constrained()[k]) rhs[k] = 0.0;
  if (!ls_.solve(rhs, du_)) return true;
  // Keep the predictor only if it lowers the free residual of the plain guess: near a singular
  // tangent (a bifurcation of the path, docs/prism-bifurcation.md) K_ff^-1 amplifies round-off
  // along the near-null mode and the "prediction" leaves the path.
  Vec trial = guess_ + du_;
  if (sys_.net_force(trial, gp_) && sys_.net_force(guess_, gm_)) {
    double rt = 0.0, rg = 0.0;
    for (long k = 0; k < N_; ++k)
      if (!sys_.constrained()[k])
        rt = std::max(rt, std::abs(gp_[k])), rg = std::max(rg, std::abs(gm_[k]));
    if (rt < rg) guess_ = trial;
  }
  return true;
}

// Stick contact at the converged guess_ (nodes at it, reactions in g_): tie penetrating
// slaves, release tied slaves the wall would pull. Returns whether the tie set changed.
bool StaticPath::update_contact(double t1) {
  bool changed = false;
  for (auto& wl : walls_) {
    const double d = wl.displacement(t1);
    for (std::size_t s = 0; s < wl.slaves.size(); ++s) {
      const Index i = wl.slaves[s];
      if (!wl.tied[s]) {
        const double gap = wl.gap(nd_, i, d);
        if (gap < -tol_gap_) {
          wl.tied[s] = 1;
          for (int k = 0; k < 3; ++k) wl.anchor[s][k] = nd_.x[k][i] - gap * wl.n[k];
          wl.d_anchor[s] = d;
          changed = true;
        }
      } else {
        double rn = 0.0;
        for (int k = 0; k < 3; ++k)
          if (wl.axis < 0 || k == wl.axis) rn += g_[sys_.dof(i, k)] * wl.n[k];
        if (rn < -10 * opt_.force_tol * kin_.fref) {
          wl.tied[s] = 0;
          changed = true;
        }
      }
    }
  }
  return changed;
}

// One load step tn -> t1 from the converged un. Returns true and leaves u in guess_.
bool StaticPath::try_step(double t1, StaticStepInfo& info) {
  Vec bc1 = bc_disp_;
  sys_.integrate_bc(tn_, t1, bc1);
  for (long k = 0; k < N_; ++k)
    if (sys_.bc_constrained()[k]) sys_.target()[k] = bc1[k];
  apply_wall_targets(t1);
  w_.setZero();
  for (long k = 0; k < N_; ++k)
    if (sys_.constrained()[k]) w_[k] = sys_.target()[k] - un_[k];
  guess_ = un_ + w_;
  if (!predict()) return false;
  for (int pass = 0;; ++pass) {
    info.contact_passes = pass;
    if (!sys_.net_force(guess_, g_)) return false;
    double gc = 0.0, gf = 0.0;
    for (long k = 0; k < N_; ++k) {
      double& m = sys_.constrained()[k] ? gc : gf;
      m = std::max(m, std::abs(g_[k]));
    }
    // Floor: the nodal force of a 1e-3 strain (mean free tangent diagonal x node spacing), so
    // that the relative test stays above round-off when the loads are tiny (the first steps
    // of a smooth ramp move the grip by 1e-7 mm).
    kin_.fref = std::max(
        {kin_.fref, gc > 0 ? gc : gf, 1e-3 * sys_.constraint_scale() * sys_.length_scale()});
    N_VConst(1.0 / kin_.fref, fscale_.get());
    Eigen::Map<Vec>(N_VGetArrayPointer(u_.get()), N_) = guess_;
    kin_.info = &info;
    sundials::check(KINSetNoInitSetup(kmem_.get(), opt_.max_setup_calls > 1 && factor_current_ &&
                                                       !opt_.setup_each_step),
                    "KINSetNoInitSetup");
    const int flag = KINSol(kmem_.get(), u_.get(), KIN_LINESEARCH, uscale_.get(), fscale_.get());
    kin_.info = nullptr;
    last_flag_ = flag;
    long nni = 0, nfe = 0, nje = 0;
    KINGetNumNonlinSolvIters(kmem_.get(), &nni);
    KINGetNumFuncEvals(kmem_.get(), &nfe);
    KINGetNumJacEvals(kmem_.get(), &nje);
    info.newton_iterations += static_cast<int>(nni);
    info.residual_evaluations += static_cast<int>(nfe);
    info.tangent_setups += static_cast<int>(nje);
    if (nje > 0) factor_current_ = ls_.factorized();
    if (flag < 0) {
      factor_current_ = false;  // the factorisation may belong to a diverged iterate
      return false;
    }
    guess_ = Eigen::Map<const Vec>(N_VGetArrayPointer(u_.get()), N_);
    if (!sys_.residual(guess_, g_)) return false;
    info.residual = kin_.free_norm(g_) / kin_.fref;
    info.iterate_residuals.push_back(info.residual);
    if (!(info.residual <= opt_.force_tol)) return false;
    sys_.net_force(guess_, g_);  // reactions on constrained rows; the model now sits at guess_
    if (!update_contact(t1)) return true;
    if (pass + 1 >= opt_.max_contact_passes) return false;
    refresh_constrained();
    apply_wall_targets(t1);
    for (long k = 0; k < N_; ++k)
      if (sys_.constrained()[k]) guess_[k] = sys_.target()[k];
    factor_current_ = false;
  }
}

// Load steps from tn to the output time T: doubled after an easy step (<= 6 Newton
// iterations), halved after a failure down to interval / 2^max_step_halvings.
void StaticPath::advance_to(double T, double interval, StaticStats& st, StaticStepInfo& info_last) {
  double dt = interval / std::max(1, opt_.initial_substeps);
  const double dt_min = interval / std::ldexp(1.0, opt_.max_step_halvings);
  while (tn_ < T * (1 - 1e-13) && T - tn_ > 1e-14 * std::max(1.0, T)) {
    double t1 = std::min(T, tn_ + dt);
    if (T - t1 < 1e-9 * interval) t1 = T;
    StaticStepInfo info;
    info.t = t1;
    info.dt = t1 - tn_;
    // Walls and BC state of the converged step, to restore on failure.
    const auto walls_saved = walls_;
    if (try_step(t1, info)) {
      un_ = guess_;
      sys_.integrate_bc(tn_, t1, bc_disp_);
      tn_ = t1;
      ++st.steps;
      st.newton_iterations += info.newton_iterations;
      info_last = info;
      st.step_info.push_back(info);
      if (info.newton_iterations <= 6) dt = std::min(interval, 2 * dt);
    } else {
      walls_ = walls_saved;
      refresh_constrained();
      factor_current_ = false;
      ++st.failed_steps;
      dt *= 0.5;
      if (dt < dt_min) {
        std::ostringstream msg;
        msg << "static path: load step fell below " << dt_min << " ms at t = " << tn_
            << " ms (KINSOL flag " << last_flag_ << ", " << KINGetReturnFlagName(last_flag_) << ")";
        throw SimulationFailure(SimulationFailure::Kind::time_step_too_small, "static", -1, tn_,
                                msg.str());
      }
      sys_.net_force(un_, g_);
    }
  }
}

StaticStats StaticPath::run() {
  StaticStats st;
  st.colors = sys_.colors();
  for (long k = 0; k < N_; ++k) (sys_.bc_constrained()[k] ? st.constrained_dofs : st.free_dofs)++;
  st.dependent_dofs = 3L * static_cast<long>(nd_.size()) - N_;
  start();
  double t_prev_out = 0.0;
  for (double T : output_times(opt_)) {
    StaticStepInfo info_last;
    advance_to(T, T - t_prev_out, st, info_last);
    // Stability of the converged state (StaticOptions::check_stability): the free block of the
    // exact tangent at un is positive definite or the path has passed a bifurcation or limit
    // point (tangent_spectrum.hpp). The tangent assembled here is not the factorised one.
    state_.positive_definite.reset();
    if (opt_.check_stability) {
      std::vector<long> dofs;
      state_.positive_definite =
          sys_.assemble_tangent(un_) && is_positive_definite(free_block(sys_, dofs));
      factor_current_ = false;
    }
    // Model state and reactions at the converged un.
    sys_.net_force(un_, g_);
    report(tn_, info_last);
    t_prev_out = T;
  }
  const auto& c = sys_.counters();
  st.tangent_assemblies = static_cast<int>(c.tangent_assemblies);
  st.residual_evaluations = static_cast<int>(c.residual_evaluations);
  st.tangent_residual_evaluations = static_cast<int>(c.tangent_residual_evaluations);
  st.tangent_seconds = c.tangent_seconds;
  st.residual_seconds = c.residual_seconds;
  st.factorizations = ls_.stats().numeric;
  st.symbolic_analyses = ls_.stats().symbolic;
  st.symbolic_seconds = ls_.stats().symbolic_seconds;
  st.numeric_seconds = ls_.stats().numeric_seconds;
  st.solve_seconds = ls_.stats().solve_seconds;
  st.used_ldlt_fallback = ls_.stats().ldlt_factorizations > 0;
  st.ldlt_factorizations = ls_.stats().ldlt_factorizations;
  st.wall_seconds = std::chrono::duration<double>(Clock::now() - wall0_).count();
  return st;
}

}  // namespace

StaticStats solve_static_path(Model& model, const StaticOptions& opt,
                              const StaticCallback& callback) {
  return StaticPath(model, opt, callback).run();
}

}  // namespace calib::fe
