#include "calib/fe/static/static_system.hpp"

#include "calib/fe/cable.hpp"
#include "calib/fe/embedded.hpp"
#include "calib/fe/failure.hpp"
#include "calib/fe/hex8.hpp"
#include "calib/fe/hex8_stiffness.hpp"
#include "calib/fe/rigid_wall.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace calib::fe {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

[[noreturn]] void setup_failure(const std::string& where, const std::string& what) {
  throw SimulationFailure(SimulationFailure::Kind::setup, where, -1, 0.0, "static path: " + what);
}
}  // namespace

StaticSystem::StaticSystem(Model& model, const StaticOptions& options) : model_(model) {
  model_.initialize();  // lumped masses (unused here) and a clean energy history
  Nodes& nd = model_.nodes();
  const std::size_t n = nd.size();

  // Dependent (embedded) nodes and the constraints we understand.
  slot_.assign(n, 0);
  for (const auto& c : model_.constraints()) {
    if (const auto* e = dynamic_cast<const EmbeddedCords*>(c.get())) {
      embedded_.push_back(e);
      for (std::size_t b = 0; b < e->size(); ++b) slot_[e->node(b)] = -1;
    } else if (!dynamic_cast<const RigidWall*>(c.get())) {
      setup_failure(c->name(), "constraint '" + c->name() +
                                   "' has no static treatment (EmbeddedCords and RigidWall do)");
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (slot_[i] == 0 || slot_[i] > 0) {
      slot_[i] = static_cast<Index>(slot_node_.size());
      slot_node_.push_back(static_cast<Index>(i));
    }
  for (int d = 0; d < 3; ++d) {
    x0_[d] = nd.x[d];
    std::fill(nd.v[d].begin(), nd.v[d].end(), 0.0);  // no rates: no bulk viscosity, no damping
  }

  // Length scale: the mean node spacing (bounding-box volume per node, or its diagonal).
  std::array<double, 3> lo{}, hi{};
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::numeric_limits<double>::infinity();
    hi[d] = -lo[d];
    for (Index i : slot_node_) {
      lo[d] = std::min(lo[d], nd.X[d][i]);
      hi[d] = std::max(hi[d], nd.X[d][i]);
    }
  }
  const double vol = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  const double diag =
      std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double ns = std::max<double>(1.0, static_cast<double>(slot_node_.size()));
  L_ = vol > 0 ? std::cbrt(vol / ns) : diag / std::cbrt(ns);
  if (!(L_ > 0)) L_ = 1.0;
  h_ = options.fd_relative_step * L_;

  probe_boundary_conditions();
  constrained_ = bc_mask_;
  target_ = Eigen::VectorXd::Zero(size());
  build_graph(options);
  tangent_ = options.tangent;
  build_exact_plan();
  s_ = 1.0;
}

void StaticSystem::probe_boundary_conditions() {
  // BoundaryConditions keeps its lists private; apply() is its only window. Probing it with
  // v = 0 and v = e_d separates the affine part (prescribed velocities) from the linear part
  // (symmetry projections, fixed DOFs), which must be "keep" or "zero" per component for the
  // DOF-wise static treatment.
  const std::size_t n = model_.nodes().size();
  std::array<std::vector<unsigned char>, 3> mask;
  model_.bc().constrained_mask(n, mask);
  for (int d = 0; d < 3; ++d) {
    probe_.v[d].assign(n, 0.0);
    probe_R_[d].assign(n, 0.0);
  }
  probe_.m.assign(n, 1.0);
  auto run = [&](double t, int unit) {
    for (int d = 0; d < 3; ++d)
      std::fill(probe_.v[d].begin(), probe_.v[d].end(), unit == d ? 1.0 : 0.0);
    model_.bc().apply(probe_, t, 1.0, probe_R_);
    return probe_.v;
  };
  const auto v0 = run(0.0, -1);
  bc_mask_.assign(size(), 0);
  for (int u = 0; u < 3; ++u) {
    const auto vu = run(0.0, u);
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) {
        const double lin = vu[d][i] - v0[d][i];
        const double expect_free = d == u ? 1.0 : 0.0;
        const bool constrained_here = mask[d][i] != 0;
        if (d != u && lin != 0.0)
          setup_failure(
              "boundary",
              "node " + std::to_string(i) +
                  " has an oblique symmetry plane (only axis-aligned planes are supported)");
        if (d == u && !(lin == 0.0 || lin == expect_free))
          setup_failure("boundary", "node " + std::to_string(i) +
                                        " has a boundary condition that is not DOF-wise");
        if (d == u && constrained_here != (lin == 0.0))
          setup_failure("boundary",
                        "node " + std::to_string(i) + ": constrained mask and apply() disagree");
      }
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d)
      if (mask[d][i]) {
        if (slot_[i] < 0)
          setup_failure("boundary",
                        "node " + std::to_string(i) +
                            " is an embedded (dependent) node with a boundary condition");
        bc_mask_[dof(static_cast<Index>(i), d)] = 1;
      }
}

void StaticSystem::integrate_bc(double t0, double t1, Eigen::VectorXd& disp) const {
  if (!(t1 > t0)) return;
  // Composite 3-point Gauss-Legendre (exact to degree 5 per panel): the ramps of boundary.hpp
  // are smooth except for a jump in acceleration at t_ramp, which fine panels make harmless.
  std::vector<long> dofs;
  for (long k = 0; k < size(); ++k)
    if (bc_mask_[k]) dofs.push_back(k);
  if (dofs.empty()) return;
  const int panels = std::max(8, static_cast<int>(std::ceil((t1 - t0) / 1e-3)));  // <= 1 us panels
  const int np = std::min(panels, 4096);
  const double hp = (t1 - t0) / np;
  const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)},
               gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  for (int p = 0; p < np; ++p)
    for (int q = 0; q < 3; ++q) {
      const double t = t0 + hp * (p + 0.5 + 0.5 * gx[q]);
      for (long k : dofs) probe_.v[k % 3][node_of_dof(k)] = 0.0;
      model_.bc().apply(probe_, t, 1.0, probe_R_);
      for (long k : dofs) disp[k] += 0.5 * hp * gw[q] * probe_.v[k % 3][node_of_dof(k)];
    }
}

void StaticSystem::build_graph(const StaticOptions& options) {
  const Nodes& nd = model_.nodes();
  // Host nodes of each dependent node.
  std::vector<std::array<Index, 8>> hosts_of(nd.size());
  for (const auto* e : embedded_)
    for (std::size_t b = 0; b < e->size(); ++b) hosts_of[e->node(b)] = e->host_nodes(b);

  const Index ns = static_cast<Index>(slot_node_.size());
  std::vector<std::vector<Index>> adj(ns);
  std::vector<unsigned char> touched(ns, 0);
  std::vector<Index> elem;
  auto add_element = [&](const Index* ids, std::size_t count) {
    elem.clear();
    for (std::size_t a = 0; a < count; ++a) {
      const Index g = ids[a];
      if (slot_[g] >= 0)
        elem.push_back(slot_[g]);
      else
        for (Index h : hosts_of[g]) elem.push_back(slot_[h]);
    }
    std::sort(elem.begin(), elem.end());
    elem.erase(std::unique(elem.begin(), elem.end()), elem.end());
    for (Index a : elem) {
      touched[a] = 1;
      for (Index b : elem) adj[a].push_back(b);
    }
  };
  for (const auto& s : model_.sets()) {
    if (const auto* h = dynamic_cast<const HexSet*>(s.get())) {
      for (const Hex& hx : h->connectivity()) add_element(hx.data(), 8);
    } else if (const auto* c = dynamic_cast<const CableSet*>(s.get())) {
      for (std::size_t e = 0; e < c->size(); ++e) {
        const Index ids[2] = {c->node1(e), c->node2(e)};
        add_element(ids, 2);
      }
    } else {
      std::vector<std::vector<Index>> lists;
      if (!options.element_graph || !options.element_graph(*s, lists))
        setup_failure(s->name(), "set '" + s->name() +
                                     "' has no element graph (give StaticOptions::element_graph)");
      for (const auto& l : lists) add_element(l.data(), l.size());
    }
  }
  for (Index a = 0; a < ns; ++a) {
    auto& v = adj[a];
    v.push_back(a);
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    // A node no element touches has no stiffness: hold it where it is (a constrained DOF with
    // zero reaction) so the tangent stays nonsingular.
    if (!touched[a])
      for (int d = 0; d < 3; ++d) bc_mask_[3L * a + d] = 1;
  }

  // Distance-2 greedy colouring in node order (on a structured hex grid: 27 colours).
  std::vector<int> color(ns, -1), seen;
  for (Index a = 0; a < ns; ++a) {
    std::vector<int>& forbidden = seen;
    forbidden.clear();
    for (Index b : adj[a])
      for (Index c : adj[b])
        if (color[c] >= 0) forbidden.push_back(color[c]);
    std::sort(forbidden.begin(), forbidden.end());
    int col = 0;
    for (int f : forbidden) {
      if (f == col)
        ++col;
      else if (f > col)
        break;
    }
    color[a] = col;
    ncolor_ = std::max(ncolor_, col + 1);
  }
  groups_.assign(ncolor_, {});
  for (Index a = 0; a < ns; ++a) groups_[color[a]].push_back(a);

  // DOF pattern: 3x3 blocks for every coupled node pair, stored explicitly (zeros included) so
  // the symbolic factorisation is done once.
  const long N = size();
  K_.resize(N, N);
  Eigen::VectorXi nnz_col(N);
  for (Index a = 0; a < ns; ++a)
    for (int d = 0; d < 3; ++d) nnz_col[3 * a + d] = static_cast<int>(3 * adj[a].size());
  K_.reserve(nnz_col);
  for (Index a = 0; a < ns; ++a)
    for (int d = 0; d < 3; ++d)
      for (Index b : adj[a])
        for (int e = 0; e < 3; ++e) K_.insert(3L * b + e, 3L * a + d) = 0.0;
  K_.makeCompressed();
  transpose_of_.resize(K_.nonZeros());
  const int* outer = K_.outerIndexPtr();
  const int* inner = K_.innerIndexPtr();
  for (long j = 0; j < N; ++j)
    for (int k = outer[j]; k < outer[j + 1]; ++k) {
      const long i = inner[k];
      const int* first = inner + outer[i];
      const int* last = inner + outer[i + 1];
      const int* p = std::lower_bound(first, last, static_cast<int>(j));
      transpose_of_[k] = p - inner;
    }
  constrained_ = bc_mask_;
}

void StaticSystem::place(const Eigen::VectorXd& u) {
  Nodes& nd = model_.nodes();
  const Index ns = static_cast<Index>(slot_node_.size());
  for (Index a = 0; a < ns; ++a) {
    const Index i = slot_node_[a];
    for (int d = 0; d < 3; ++d) nd.x[d][i] = x0_[d][i] + u[3L * a + d];
  }
  for (const auto* e : embedded_) e->constrain_position(nd);
}

bool StaticSystem::force_of(const Eigen::VectorXd& u, Eigen::VectorXd& g, bool fd_sets_only) {
  const auto t0 = Clock::now();
  Nodes& nd = model_.nodes();
  const Index ns = static_cast<Index>(slot_node_.size());
  place(u);
  for (auto& f : nd.f) std::fill(f.begin(), f.end(), 0.0);
  bool ok = true;
  try {
    const auto eval = [&](ForceSet& s) {
      EnergyIncrement de;
      s.add_forces(nd, 0.0, 0.0, de);  // dt = 0: no work booked, v = 0: no bulk viscosity
    };
    if (fd_sets_only)
      for (ForceSet* s : fd_sets_) eval(*s);
    else
      for (const auto& s : model_.sets()) eval(*s);
  } catch (const SimulationFailure&) {
    ok = false;  // inverted element: KINSOL backs off (recoverable), the driver cuts the step
  }
  if (ok) {
    for (const auto* e : embedded_) e->transfer_forces(nd);
    g.resize(size());
    for (Index a = 0; a < ns; ++a) {
      const Index i = slot_node_[a];
      for (int d = 0; d < 3; ++d) g[3L * a + d] = -nd.f[d][i];
    }
    ok = g.allFinite();
  }
  ++counters_.residual_evaluations;
  counters_.residual_seconds += seconds_since(t0);
  return ok;
}

bool StaticSystem::net_force(const Eigen::VectorXd& u, Eigen::VectorXd& g) {
  return force_of(u, g, false);
}

bool StaticSystem::residual(const Eigen::VectorXd& u, Eigen::VectorXd& F) {
  if (!net_force(u, F)) return false;
  for (long k = 0; k < size(); ++k)
    if (constrained_[k]) F[k] = s_ * (u[k] - target_[k]);
  return true;
}

std::pair<int, int> StaticSystem::block(Index r, Index c) const {
  // Column 3c holds the rows of every node coupled to c, 3 per node, sorted (build_graph), and
  // columns 3c + 1, 3c + 2 repeat that list: entry (3r + d, 3c + e) = base + d + e * stride.
  const int* outer = K_.outerIndexPtr();
  const int* inner = K_.innerIndexPtr();
  const long col = 3L * c;
  const int* first = inner + outer[col];
  const int* last = inner + outer[col + 1];
  const int* p = std::lower_bound(first, last, static_cast<int>(3L * r));
  if (p == last || *p != 3L * r)
    setup_failure("tangent", "element block outside the sparsity pattern");
  return {static_cast<int>(p - inner), outer[col + 1] - outer[col]};
}

void StaticSystem::build_exact_plan() {
  // Embedded node -> (its EmbeddedCords, index) for the host stencils.
  std::vector<std::pair<const EmbeddedCords*, std::size_t>> dep(model_.nodes().size(),
                                                                {nullptr, 0});
  for (const auto* e : embedded_)
    for (std::size_t b = 0; b < e->size(); ++b) dep[e->node(b)] = {e, b};
  for (const auto& s : model_.sets()) {
    if (const auto* h = dynamic_cast<const HexSet*>(s.get())) {
      HexPlan p;
      p.set = h;
      const auto& conn = h->connectivity();
      p.base.resize(64 * conn.size());
      p.stride.resize(8 * conn.size());
      for (std::size_t e = 0; e < conn.size(); ++e)
        for (int b = 0; b < 8; ++b) {
          if (slot_[conn[e][b]] < 0)
            setup_failure(h->name(), "a hex node is an embedded (dependent) node");
          for (int a = 0; a < 8; ++a) {
            const auto [base, stride] = block(slot_[conn[e][a]], slot_[conn[e][b]]);
            p.base[64 * e + 8 * a + b] = base;
            p.stride[8 * e + b] = stride;
          }
        }
      hex_plans_.push_back(std::move(p));
    } else if (const auto* c = dynamic_cast<const CableSet*>(s.get())) {
      CablePlan p;
      p.set = c;
      p.ptr.assign(1, 0);
      // End stencil: (slot, weight) pairs, the node itself or its 8 hosts with N_I(xi_b).
      struct St {
        Index slot[8];
        double w[8];
        int n;
      };
      const auto stencil = [&](Index node) {
        St st{};
        if (slot_[node] >= 0) {
          st.slot[0] = slot_[node];
          st.w[0] = 1.0;
          st.n = 1;
        } else {
          const auto& [emb, b] = dep[node];
          for (int k = 0; k < 8; ++k) {
            st.slot[k] = slot_[emb->host_nodes(b)[k]];
            st.w[k] = emb->weights(b)[k];
          }
          st.n = 8;
        }
        return st;
      };
      for (std::size_t e = 0; e < c->size(); ++e) {
        const St ends[2] = {stencil(c->node1(e)), stencil(c->node2(e))};
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j)
            for (int k = 0; k < ends[i].n; ++k)
              for (int l = 0; l < ends[j].n; ++l) {
                const auto [base, stride] = block(ends[i].slot[k], ends[j].slot[l]);
                p.entries.push_back(
                    {base, stride, (i == j ? 1.0 : -1.0) * ends[i].w[k] * ends[j].w[l]});
              }
        p.ptr.push_back(static_cast<int>(p.entries.size()));
      }
      cable_plans_.push_back(std::move(p));
    } else {
      fd_sets_.push_back(s.get());
    }
  }
}

bool StaticSystem::add_exact_stiffness() {
  double* val = K_.valuePtr();
  const Nodes& nd = model_.nodes();
  for (const HexPlan& p : hex_plans_) {
    const bool ok = for_each_hex_stiffness(*p.set, nd, [&](std::size_t e, const HexMatrix& Ke) {
      const int* base = &p.base[64 * e];
      const int* stride = &p.stride[8 * e];
      for (int a = 0; a < 8; ++a)
        for (int b = 0; b < 8; ++b) {
          double* blk = val + base[8 * a + b];
          const int st = stride[b];
          for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) blk[i + j * st] += Ke[(3 * a + i) * 24 + 3 * b + j];
        }
    });
    if (!ok) return false;
  }
  for (const CablePlan& p : cable_plans_)
    for (std::size_t e = 0; e < p.set->size(); ++e) {
      const std::array<double, 9> Kb = p.set->stiffness_block(nd, e);
      bool any = false;
      for (double v : Kb) any = any || v != 0.0;
      if (!any) continue;  // slack
      for (int k = p.ptr[e]; k < p.ptr[e + 1]; ++k) {
        const CableEntry& c = p.entries[k];
        double* blk = val + c.base;
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i) blk[i + j * c.stride] += c.coef * Kb[3 * i + j];
      }
    }
  return true;
}

bool StaticSystem::fd_columns(const Eigen::VectorXd& u, bool fd_sets_only) {
  double* val = K_.valuePtr();
  const int* outer = K_.outerIndexPtr();
  const int* inner = K_.innerIndexPtr();
  const double inv2h = 0.5 / h_;
  up_ = u;
  for (const auto& group : groups_) {
    for (int d = 0; d < 3; ++d) {
      bool any = false;
      for (Index a : group)
        if (!constrained_[3L * a + d]) any = true;
      if (!any) continue;
      for (Index a : group)
        if (!constrained_[3L * a + d]) up_[3L * a + d] = u[3L * a + d] + h_;
      bool ok = force_of(up_, gp_, fd_sets_only);
      for (Index a : group)
        if (!constrained_[3L * a + d]) up_[3L * a + d] = u[3L * a + d] - h_;
      ok = ok && force_of(up_, gm_, fd_sets_only);
      counters_.tangent_residual_evaluations += 2;
      for (Index a : group)
        if (!constrained_[3L * a + d]) up_[3L * a + d] = u[3L * a + d];
      if (!ok) return false;
      for (Index a : group) {
        const long j = 3L * a + d;
        if (constrained_[j]) continue;
        for (int k = outer[j]; k < outer[j + 1]; ++k)
          val[k] += (gp_[inner[k]] - gm_[inner[k]]) * inv2h;
      }
    }
  }
  return true;
}

bool StaticSystem::assemble_tangent(const Eigen::VectorXd& u) {
  const auto t0 = Clock::now();
  const long N = size();
  double* val = K_.valuePtr();
  const int* outer = K_.outerIndexPtr();
  const int* inner = K_.innerIndexPtr();
  std::fill(val, val + K_.nonZeros(), 0.0);
  bool ok = true;
  if (tangent_ == StaticTangent::finite_difference) {
    ok = fd_columns(u, false);
  } else {
    if (!fd_sets_.empty()) ok = fd_columns(u, true);  // sets without a closed form
    if (ok) {
      place(u);
      ok = add_exact_stiffness();
    }
  }
  if (ok) {
    for (long k = 0; k < K_.nonZeros(); ++k) ok = ok && std::isfinite(val[k]);
  }
  if (ok) {
    // Free columns: constrained rows are not equations of the free block.
    for (long j = 0; j < N; ++j)
      if (!constrained_[j])
        for (int k = outer[j]; k < outer[j + 1]; ++k)
          if (constrained_[inner[k]]) val[k] = 0.0;
    // Constraint scale: the mean free diagonal, so constrained rows are stiffness-sized.
    double sum = 0.0;
    long cnt = 0;
    for (long j = 0; j < N; ++j) {
      if (constrained_[j]) continue;
      for (int k = outer[j]; k < outer[j + 1]; ++k)
        if (inner[k] == j) {
          sum += std::abs(val[k]);
          ++cnt;
        }
    }
    if (cnt > 0 && sum > 0) s_ = sum / cnt;
    for (long j = 0; j < N; ++j) {
      if (!constrained_[j]) continue;
      for (int k = outer[j]; k < outer[j + 1]; ++k) val[k] = inner[k] == j ? s_ : 0.0;
    }
    // Symmetrise (removes FD noise or round-off; constrained rows/columns are already symmetric).
    for (long j = 0; j < N; ++j)
      for (int k = outer[j]; k < outer[j + 1]; ++k) {
        const long kt = transpose_of_[k];
        if (kt > k) {
          const double m = 0.5 * (val[k] + val[kt]);
          val[k] = m;
          val[kt] = m;
        }
      }
    // The FD variant left the model at the last perturbed state: put it back at u.
    if (tangent_ == StaticTangent::finite_difference) {
      ok = net_force(u, gp_);
      ++counters_.tangent_residual_evaluations;
    } else if (!fd_sets_.empty()) {
      place(u);
    }
  }
  ++counters_.tangent_assemblies;
  counters_.tangent_seconds += seconds_since(t0);
  return ok;
}

Eigen::VectorXd StaticSystem::current_displacement() const {
  const Nodes& nd = model_.nodes();
  Eigen::VectorXd u(size());
  for (std::size_t a = 0; a < slot_node_.size(); ++a)
    for (int d = 0; d < 3; ++d) u[3L * a + d] = nd.x[d][slot_node_[a]] - x0_[d][slot_node_[a]];
  return u;
}

}  // namespace calib::fe
