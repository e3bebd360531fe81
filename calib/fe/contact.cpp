#include "calib/fe/contact.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace calib::fe {

MasterSurface shell_master_surface(const ShellSet& shells) {
  MasterSurface m;
  m.segments = shells.quads();
  m.thickness.assign(m.segments.size(), shells.options().thickness);
  const double E = shells.material().E, nu = shells.material().nu;
  m.bulk_modulus = E / (3.0 * (1.0 - 2.0 * nu));
  return m;
}

namespace {

inline double dot3(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

double quad_area(const Nodes& nodes, const Quad& q) {
  double a[3], b[3];
  for (int d = 0; d < 3; ++d) {
    a[d] = nodes.x[d][q[2]] - nodes.x[d][q[0]];
    b[d] = nodes.x[d][q[3]] - nodes.x[d][q[1]];
  }
  const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                       a[0] * b[1] - a[1] * b[0]};
  return 0.5 * std::sqrt(dot3(c, c));
}

struct Projection {
  double xi = 0, eta = 0, N[4] = {0, 0, 0, 0}, p[3] = {0, 0, 0}, n[3] = {0, 0, 0};
  bool inside = false;
};

Projection evaluate(const double X[4][3], double xi, double eta);

// Closest point of x_s on the bilinear segment (7.1 step 2): Gauss-Newton on the two
// orthogonality conditions (exact in one step for flat parallelograms), with the normal
// x_xi x x_eta at the result.
Projection project(const double xs[3], const double X[4][3]) {
  static constexpr double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  double xi = 0, eta = 0;
  double txi[3], teta[3];
  for (int it = 0; it < 6; ++it) {
    double N[4], p[3] = {0, 0, 0};
    for (int I = 0; I < 4; ++I) N[I] = 0.25 * (1 + sx[I] * xi) * (1 + sy[I] * eta);
    for (int d = 0; d < 3; ++d) {
      txi[d] = teta[d] = 0;
      for (int I = 0; I < 4; ++I) {
        p[d] += N[I] * X[I][d];
        txi[d] += 0.25 * sx[I] * (1 + sy[I] * eta) * X[I][d];
        teta[d] += 0.25 * sy[I] * (1 + sx[I] * xi) * X[I][d];
      }
    }
    const double r[3] = {xs[0] - p[0], xs[1] - p[1], xs[2] - p[2]};
    const double a = dot3(txi, txi), b = dot3(txi, teta), c = dot3(teta, teta);
    const double f1 = dot3(r, txi), f2 = dot3(r, teta);
    const double det = a * c - b * b;
    if (!(det > 0)) break;
    const double dxi = (c * f1 - b * f2) / det, deta = (a * f2 - b * f1) / det;
    xi = std::clamp(xi + dxi, -1.5, 1.5);
    eta = std::clamp(eta + deta, -1.5, 1.5);
    if (std::abs(dxi) + std::abs(deta) < 1e-12) break;
  }
  return evaluate(X, xi, eta);
}

// Point, shape functions and unit normal of the segment at (xi, eta); inside = within
// |xi|, |eta| <= 1 + 1e-6.
Projection evaluate(const double X[4][3], double xi, double eta) {
  static constexpr double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  Projection P;
  double txi[3], teta[3];
  P.xi = xi;
  P.eta = eta;
  for (int I = 0; I < 4; ++I) P.N[I] = 0.25 * (1 + sx[I] * xi) * (1 + sy[I] * eta);
  for (int d = 0; d < 3; ++d) {
    P.p[d] = 0;
    txi[d] = teta[d] = 0;
    for (int I = 0; I < 4; ++I) {
      P.p[d] += P.N[I] * X[I][d];
      txi[d] += 0.25 * sx[I] * (1 + sy[I] * eta) * X[I][d];
      teta[d] += 0.25 * sy[I] * (1 + sx[I] * xi) * X[I][d];
    }
  }
  double n[3] = {txi[1] * teta[2] - txi[2] * teta[1], txi[2] * teta[0] - txi[0] * teta[2],
                 txi[0] * teta[1] - txi[1] * teta[0]};
  const double ln = std::sqrt(dot3(n, n));
  if (ln > 0)
    for (int d = 0; d < 3; ++d) P.n[d] = n[d] / ln;
  const double tol = 1.0 + 1e-6;
  P.inside = ln > 0 && std::abs(xi) <= tol && std::abs(eta) <= tol;
  return P;
}

inline long long cell_key(long long i, long long j, long long k) {
  // 21 bits per axis (offset to keep them non-negative).
  const long long o = 1LL << 20;
  return ((i + o) << 42) | ((j + o) << 21) | (k + o);
}

}  // namespace

std::vector<double> solid_face_stiffness(const Nodes& nodes, const NodeSet& slaves,
                                         const QuadConnectivity& faces,
                                         const std::vector<double>& face_volume, double K) {
  if (faces.size() != face_volume.size())
    throw std::invalid_argument("solid_face_stiffness: one volume per face");
  std::vector<double> k(slaves.size(), 0.0);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const double A = quad_area(nodes, faces[f]);
    const double kf = K * A * A / face_volume[f];
    for (Index n : faces[f]) {
      auto it = std::lower_bound(slaves.begin(), slaves.end(), n);
      if (it != slaves.end() && *it == n) {
        auto& kk = k[static_cast<std::size_t>(it - slaves.begin())];
        kk = std::max(kk, kf);
      }
    }
  }
  return k;
}

NodeToSurfaceContact::NodeToSurfaceContact(std::string name, NodeSet slaves,
                                           std::vector<double> slave_stiffness,
                                           MasterSurface master, ContactOptions options)
    : name_(std::move(name)),
      slaves_(std::move(slaves)),
      ks_(std::move(slave_stiffness)),
      master_(std::move(master)),
      opt_(options) {
  if (!std::is_sorted(slaves_.begin(), slaves_.end()))
    throw std::invalid_argument("NodeToSurfaceContact: slaves must be sorted");
  if (!ks_.empty() && ks_.size() != slaves_.size())
    throw std::invalid_argument("NodeToSurfaceContact: one slave stiffness per slave");
  if (master_.thickness.size() != master_.segments.size())
    throw std::invalid_argument("NodeToSurfaceContact: one thickness per master segment");
  if (opt_.soft != 0 && opt_.soft != 1)
    throw std::invalid_argument("NodeToSurfaceContact: SOFT 0 or 1");
  state_.assign(slaves_.size(), {});
  master_nodes_ = nodes_of(master_.segments);
  touched_ = merge(slaves_, master_nodes_);
  // Edges shared by two segments (edge e of a segment: eta = -1, xi = +1, eta = +1, xi = -1 for
  // e = 0..3, i.e. nodes (e, e + 1)): only across these may a slave in a convex-edge gap be taken.
  std::vector<std::pair<std::pair<Index, Index>, int>> edges;
  for (std::size_t s = 0; s < master_.segments.size(); ++s)
    for (int e = 0; e < 4; ++e) {
      const Index a = master_.segments[s][e], b = master_.segments[s][(e + 1) % 4];
      edges.push_back({{std::min(a, b), std::max(a, b)}, static_cast<int>(4 * s + e)});
    }
  std::sort(edges.begin(), edges.end());
  interior_edge_.assign(4 * master_.segments.size(), 0);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const bool shared = (k > 0 && edges[k - 1].first == edges[k].first) ||
                        (k + 1 < edges.size() && edges[k + 1].first == edges[k].first);
    if (shared) interior_edge_[static_cast<std::size_t>(edges[k].second)] = 1;
  }
}

void NodeToSurfaceContact::reset() {
  state_.assign(slaves_.size(), {});
  for (auto& c : fc_prev_) std::fill(c.begin(), c.end(), 0.0);
  e_total_ = e_fric_ = max_pen_ = max_pen_ratio_ = dt0_ = 0.0;
  gap_contacts_ = 0;
  spring_dt_ = 1e300;
  km_.clear();
  grid_valid_ = false;
}

void NodeToSurfaceContact::build_grid(const Nodes& nodes, double h, double pre, double skin) {
  const std::size_t ns = master_.segments.size();
  const double inflate = pre + skin;
  const double cell = std::max(h, 2.0 * inflate) + 1e-12;
  grid_cell_ = cell;
  grid_pre_ = pre;
  grid_skin_ = skin;
  grid_valid_ = true;
  ++grid_builds_;
  for (int d = 0; d < 3; ++d) {
    grid_x_[d].resize(master_nodes_.size());
    for (std::size_t k = 0; k < master_nodes_.size(); ++k)
      grid_x_[d][k] = nodes.x[d][master_nodes_[k]];
  }
  cells_.resize(ns);
  long long cmin[3] = {0, 0, 0}, cmax[3] = {-1, -1, -1};
  std::size_t entries = 0;
  for (std::size_t s = 0; s < ns; ++s) {
    const auto& b = box_[s];
    auto& c = cells_[s];
    for (int d = 0; d < 3; ++d) {
      c[d] = static_cast<long long>(std::floor((b[d] - inflate) / cell));
      c[3 + d] = static_cast<long long>(std::floor((b[3 + d] + inflate) / cell));
      cmin[d] = s == 0 ? c[d] : std::min(cmin[d], c[d]);
      cmax[d] = s == 0 ? c[3 + d] : std::max(cmax[d], c[3 + d]);
    }
    entries += static_cast<std::size_t>((c[3] - c[0] + 1) * (c[4] - c[1] + 1) * (c[5] - c[2] + 1));
  }
  // Dense unless the boxes are spread over many more cells than they fill (a segment flung far
  // away): then the sorted list, whose cost does not depend on the extent.
  double ncell = 1.0;
  for (int d = 0; d < 3; ++d) {
    glo_[d] = cmin[d];
    gn_[d] = cmax[d] - cmin[d] + 1;
    ncell *= static_cast<double>(std::max<long long>(gn_[d], 0));
  }
  dense_ = ns > 0 && ncell <= 8.0 * static_cast<double>(entries) + 4096.0;
  if (dense_) {
    const auto nc = static_cast<std::size_t>(ncell);
    cell_ptr_.assign(nc + 1, 0);
    auto cid = [&](long long i, long long j, long long k) {
      return static_cast<std::size_t>(((k - glo_[2]) * gn_[1] + (j - glo_[1])) * gn_[0] +
                                      (i - glo_[0]));
    };
    for (std::size_t s = 0; s < ns; ++s) {
      const auto& c = cells_[s];
      for (long long k = c[2]; k <= c[5]; ++k)
        for (long long j = c[1]; j <= c[4]; ++j)
          for (long long i = c[0]; i <= c[3]; ++i) ++cell_ptr_[cid(i, j, k) + 1];
    }
    for (std::size_t c = 0; c < nc; ++c) cell_ptr_[c + 1] += cell_ptr_[c];
    cell_seg_.resize(entries);
    // Fill with a running cursor per cell (cell_ptr_[c] advanced, restored by the shift below).
    for (std::size_t s = 0; s < ns; ++s) {
      const auto& c = cells_[s];
      for (long long k = c[2]; k <= c[5]; ++k)
        for (long long j = c[1]; j <= c[4]; ++j)
          for (long long i = c[0]; i <= c[3]; ++i)
            cell_seg_[static_cast<std::size_t>(cell_ptr_[cid(i, j, k)]++)] = static_cast<int>(s);
    }
    for (std::size_t c = nc; c > 0; --c) cell_ptr_[c] = cell_ptr_[c - 1];
    cell_ptr_[0] = 0;
  } else {
    grid_.clear();
    for (std::size_t s = 0; s < ns; ++s) {
      const auto& c = cells_[s];
      for (long long i = c[0]; i <= c[3]; ++i)
        for (long long j = c[1]; j <= c[4]; ++j)
          for (long long k = c[2]; k <= c[5]; ++k)
            grid_.push_back({cell_key(i, j, k), static_cast<int>(s)});
    }
    std::sort(grid_.begin(), grid_.end());
    cell_seg_.resize(grid_.size());
    for (std::size_t e = 0; e < grid_.size(); ++e) cell_seg_[e] = grid_[e].second;
  }
}

// The stages of a cycle, in add_forces' order: segment stiffness and boxes, the grid check,
// per slave the search and the response, then the work of the contact forces. The per-slave
// stages are always inlined: the slave loop runs 1370 times a cycle in the plate impact, and a
// call per stage and slave costs ~8 % of add_forces there.
struct NodeToSurfaceContact::Hit {
  int seg = -1;          // segment holding the slave, -1: none
  Projection P;          // the slave's foot point on it
  bool via_gap = false;  // found by the convex-edge gap fallback
};

struct NodeToSurfaceContact::CycleSums {
  double w_fric = 0.0, spring_dt = 1e300;
  int active = 0;
};

// Master stiffness from the current segment (7.2, shell: K A / max diagonal), the segment boxes,
// the largest box side h and the reach t/2 + release depth.
void NodeToSurfaceContact::update_segments(const Nodes& nodes, double& h, double& reach) {
  const std::size_t ns = master_.segments.size();
  km_.resize(ns);
  box_.resize(ns);
  for (std::size_t s = 0; s < ns; ++s) {
    const Quad& q = master_.segments[s];
    double d13 = 0, d24 = 0;
    auto& b = box_[s];
    b = {1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
    for (int d = 0; d < 3; ++d) {
      d13 += std::pow(nodes.x[d][q[2]] - nodes.x[d][q[0]], 2);
      d24 += std::pow(nodes.x[d][q[3]] - nodes.x[d][q[1]], 2);
      for (Index i : q) {
        b[d] = std::min(b[d], nodes.x[d][i]);
        b[3 + d] = std::max(b[3 + d], nodes.x[d][i]);
      }
    }
    const double A = quad_area(nodes, q);
    km_[s] = opt_.slsfac * opt_.sfm * master_.bulk_modulus * A / std::sqrt(std::max(d13, d24));
    for (int d = 0; d < 3; ++d) h = std::max(h, b[3 + d] - b[d]);
    const double tm = opt_.ignore_thickness ? 0.0 : master_.thickness[s];
    const double rel =
        opt_.release_depth > 0 ? opt_.release_depth : (tm > 0 ? tm : 0.5 * std::sqrt(A));
    reach = std::max(reach, 0.5 * tm + rel);
  }
}

// True when the grid no longer lists a superset of the segments within `pre` of each cell
// (see add_forces): never built, pre grown, or a master node moved more than the skin.
bool NodeToSurfaceContact::grid_stale(const Nodes& nodes, double pre) const {
  if (!grid_valid_ || pre > grid_pre_ || grid_x_[0].size() != master_nodes_.size()) return true;
  for (int d = 0; d < 3; ++d) {
    const double* x = nodes.x[d].data();
    const double* x0 = grid_x_[d].data();
    double m = 0.0;
    for (std::size_t k = 0; k < master_nodes_.size(); ++k)
      m = std::max(m, std::abs(x[master_nodes_[k]] - x0[k]));
    if (m > grid_skin_) return true;
  }
  return false;
}

// Candidate segments of the cell holding x: [first, last) into cell_seg_.
[[gnu::always_inline]] inline void NodeToSurfaceContact::candidates(const double x[3],
                                                                    const int*& first,
                                                                    const int*& last) const {
  const double cell = grid_cell_;
  long long ijk[3];
  for (int d = 0; d < 3; ++d) ijk[d] = static_cast<long long>(std::floor(x[d] / cell));
  first = last = nullptr;
  if (dense_) {
    for (int d = 0; d < 3; ++d)
      if (ijk[d] < glo_[d] || ijk[d] >= glo_[d] + gn_[d]) return;
    const auto c = static_cast<std::size_t>(
        ((ijk[2] - glo_[2]) * gn_[1] + (ijk[1] - glo_[1])) * gn_[0] + (ijk[0] - glo_[0]));
    first = cell_seg_.data() + cell_ptr_[c];
    last = cell_seg_.data() + cell_ptr_[c + 1];
    return;
  }
  auto range = std::equal_range(grid_.begin(), grid_.end(),
                                std::pair<long long, int>{cell_key(ijk[0], ijk[1], ijk[2]), -1},
                                [](const auto& a, const auto& b) { return a.first < b.first; });
  first = cell_seg_.data() + (range.first - grid_.begin());
  last = cell_seg_.data() + (range.second - grid_.begin());
}

// The segment holding slave position xs (7.1 step 2): of the candidates whose box inflated by
// pre holds it, the one with the smallest |distance| among those it projects inside; if none,
// the gap fallback (header: kGapExcess).
[[gnu::always_inline]] inline NodeToSurfaceContact::Hit NodeToSurfaceContact::find_segment(
    const Nodes& nodes, const double xs[3], double pre) const {
  const int *first = nullptr, *last = nullptr;
  candidates(xs, first, last);
  Hit hit;
  double best_abs = 1e300;
  // Gap fallback: the candidate whose projection overshoots only across interior edges, by the
  // least (see below).
  int gap = -1;
  double gap_excess = kGapExcess, gap_xi = 0, gap_eta = 0;
  double gapX[4][3];
  for (const int* it = first; it != last; ++it) {
    const int s = *it;
    // Box test before the Newton projection: a segment can hold the slave in contact only if
    // |dist| < t/2 + release <= reach, and then the slave lies within reach of the foot point,
    // which is in the segment's box (|xi|, |eta| <= 1 + 1e-6); 1.25 reach covers the 1e-6
    // extrapolation and an unconverged tangential residual. Skipped segments could only have
    // been the nearest of segments all out of reach (no contact either way; the slave's side
    // is then re-taken when it comes within reach, at least reach - t/2 before touching, far
    // more than one cycle's motion). Most cell candidates fail it (cells are > 2 pre wide).
    const auto& bx = box_[s];
    if (xs[0] < bx[0] - pre || xs[0] > bx[3] + pre || xs[1] < bx[1] - pre || xs[1] > bx[4] + pre ||
        xs[2] < bx[2] - pre || xs[2] > bx[5] + pre)
      continue;
    double X[4][3];
    for (int I = 0; I < 4; ++I)
      for (int d = 0; d < 3; ++d) X[I][d] = nodes.x[d][master_.segments[s][I]];
    const Projection P = project(xs, X);
    if (!P.inside) {
      // A slave over a convex edge between two segments (a ridge, however slight: the plate
      // bent under the impact, or a slave row exactly over a node row) projects just outside
      // both, by about dist tan(kink / 2); found by neither it gets no force and its side is
      // reset, and it sinks (section 8 case: a slave over the panel's Y = 0 node row, missed for
      // 28 cycles by < 0.0006 in eta, found again 0.76 mm = 38 % of t deep;
      // docs/validation-plate-impact.md). Remember the candidate that overshoots the least, if only
      // across interior edges.
      const double ex = std::max(std::abs(P.xi), std::abs(P.eta)) - 1.0;
      const std::size_t e0 = 4 * static_cast<std::size_t>(s);
      const bool across_interior =
          (P.eta >= -1.0 || interior_edge_[e0 + 0]) && (P.xi <= 1.0 || interior_edge_[e0 + 1]) &&
          (P.eta <= 1.0 || interior_edge_[e0 + 2]) && (P.xi >= -1.0 || interior_edge_[e0 + 3]);
      if (across_interior && ex < gap_excess) {
        gap_excess = ex;
        gap = s;
        gap_xi = P.xi, gap_eta = P.eta;
        std::copy(&X[0][0], &X[0][0] + 12, &gapX[0][0]);
      }
      continue;
    }
    const double r[3] = {xs[0] - P.p[0], xs[1] - P.p[1], xs[2] - P.p[2]};
    const double dist = dot3(r, P.n);
    // The projection must be (nearly) along the normal: the node is over this segment.
    if (std::abs(dist) < best_abs) {
      best_abs = std::abs(dist);
      hit.seg = s;
      hit.P = P;
    }
  }
  // No segment holds the slave: take the gap candidate, with the foot point clamped onto its
  // edge (or corner), i.e. contact with the edge, normal of the segment there (7.1 step 2).
  hit.via_gap = hit.seg < 0 && gap >= 0;
  if (hit.via_gap) {
    hit.seg = gap;
    hit.P = evaluate(gapX, std::clamp(gap_xi, -1.0, 1.0), std::clamp(gap_eta, -1.0, 1.0));
  }
  return hit;
}

// Penalty stiffness of slave k on segment `best` (7.2) and the mass m* of SOFT = 1 and VDC.
[[gnu::always_inline]] inline NodeToSurfaceContact::Penalty NodeToSurfaceContact::penalty(
    std::size_t k, int best, const double N[4], const Nodes& nodes) const {
  const Index sn = slaves_[k];
  double kk = km_[best];
  const bool have_slave = !ks_.empty() && ks_[k] > 0;
  const double kslave = have_slave ? opt_.slsfac * opt_.sfs * ks_[k] : 0.0;
  if (have_slave) {
    if (opt_.side == PenaltySide::slave)
      kk = kslave;
    else if (opt_.side == PenaltySide::min)
      kk = std::min(kk, kslave);
  }
  double mm = 0.0;
  for (int I = 0; I < 4; ++I) mm += N[I] * nodes.m[master_.segments[best][I]];
  const double mstar = std::min(nodes.m[sn], mm > 0 ? mm : nodes.m[sn]);
  if (opt_.soft == 1 && dt0_ > 0) kk = std::max(kk, opt_.sofscl * 0.5 * mstar / (dt0_ * dt0_));
  return {kk, mstar};
}

// Slave k at xs over segment hit.seg: the gap (7.1 step 3) and, in contact, the normal force,
// VDC, friction (7.3) and their scatter to the slave and the segment's nodes (7.1 step 4).
[[gnu::always_inline]] inline void NodeToSurfaceContact::respond(std::size_t k, const Nodes& nodes,
                                                                 const double xs[3], const Hit& hit,
                                                                 double dt, CycleSums& sums) {
  const Index sn = slaves_[k];
  SlaveState& S = state_[k];
  const int best = hit.seg;
  const Projection& P = hit.P;
  const double r[3] = {xs[0] - P.p[0], xs[1] - P.p[1], xs[2] - P.p[2]};
  const double dist = dot3(r, P.n);
  const double tm = opt_.ignore_thickness ? 0.0 : master_.thickness[best];
  const double rel =
      opt_.release_depth > 0
          ? opt_.release_depth
          : (tm > 0 ? tm : 0.5 * std::sqrt(quad_area(nodes, master_.segments[best])));
  if (S.side == 0) S.side = dist >= 0 ? 1 : -1;
  const double g = S.side * dist - 0.5 * tm;
  if (g >= 0.0) {
    S.side = dist >= 0 ? 1 : -1;  // outside: remember which side
    S.ft[0] = S.ft[1] = S.ft[2] = 0.0;
    return;
  }
  if (g <= -rel) {  // too deep: released (PENMAX-like)
    S.ft[0] = S.ft[1] = S.ft[2] = 0.0;
    return;
  }
  ++sums.active;
  if (hit.via_gap) ++gap_contacts_;
  S.pen = -g;
  max_pen_ = std::max(max_pen_, -g);
  if (tm > 0) max_pen_ratio_ = std::max(max_pen_ratio_, -g / tm);
  const auto [kk, mstar] = penalty(k, best, P.N, nodes);
  if (nodes.m[sn] > 0) sums.spring_dt = std::min(sums.spring_dt, 2.0 * std::sqrt(nodes.m[sn] / kk));
  const double fn = kk * (-g);
  double fn_total = fn;  // with VDC damping
  double nn[3];
  for (int d = 0; d < 3; ++d) nn[d] = S.side * P.n[d];
  // Friction (7.3).
  double vrel[3];
  for (int d = 0; d < 3; ++d) {
    vrel[d] = nodes.v[d][sn];
    for (int I = 0; I < 4; ++I) vrel[d] -= P.N[I] * nodes.v[d][master_.segments[best][I]];
  }
  const double vn = dot3(vrel, nn);
  if (opt_.vdc > 0)
    fn_total = std::max(0.0, fn - 0.01 * opt_.vdc * 2.0 * std::sqrt(kk * mstar) * vn);
  double vt[3] = {vrel[0] - vn * nn[0], vrel[1] - vn * nn[1], vrel[2] - vn * nn[2]};
  const double vtm = std::sqrt(dot3(vt, vt));
  double ft[3] = {0, 0, 0};
  bool sticking = false;
  if (opt_.fs > 0 || opt_.fd > 0) {
    const double mu = opt_.fd + (opt_.fs - opt_.fd) * std::exp(-opt_.dc * vtm);
    double Fy = mu * fn_total;
    if (opt_.vc > 0) Fy = std::min(Fy, opt_.vc * quad_area(nodes, master_.segments[best]));
    const FrictionUpdate fr = update_friction(S.ft, nn, vt, kk, dt, Fy);
    for (int d = 0; d < 3; ++d) ft[d] = fr.force[d];
    sticking = fr.sticking;
    sums.w_fric -= fr.work;
  }
  for (int d = 0; d < 3; ++d) S.ft[d] = ft[d];
  fn_all_ += fn_total;
  if (sticking) fn_stick_ += fn_total;
  slip_w_ += fn_total * vtm;
  for (int d = 0; d < 3; ++d) {
    fnsum_[d] += fn_total * nn[d];
    ftsum_[d] += ft[d];
    const double f = fn_total * nn[d] + ft[d];
    fc_now_[d][sn] += f;
    fsum_[d] += f;
    for (int I = 0; I < 4; ++I) fc_now_[d][master_.segments[best][I]] -= P.N[I] * f;
  }
}

void NodeToSurfaceContact::add_forces(Nodes& nodes, double, double dt, EnergyIncrement& de) {
  const std::size_t n = nodes.size();
  if (fc_prev_[0].size() != n)
    for (int d = 0; d < 3; ++d) {
      fc_prev_[d].assign(n, 0.0);
      fc_now_[d].assign(n, 0.0);
    }
  if (dt > 0 && dt0_ == 0.0) dt0_ = dt;
  double h = 0.0, reach = 0.0;
  update_segments(nodes, h, reach);
  // Search grid (7.1 step 1): each segment box inflated by pre + skin goes into every cell it
  // overlaps; a slave looks only in its own cell. A slave is tested against a segment only if it
  // lies in the segment's CURRENT box inflated by pre = 1.25 reach (box test in find_segment), so
  // the grid only has to list a superset of those segments per cell: built with boxes inflated
  // by pre + skin, it stays such a superset while no master node has moved more than `skin`
  // along any axis since the build (a box face moves at most as far as its nodes) and pre has
  // not grown. Checked every cycle (grid_stale, one pass over the master nodes), rebuilt when
  // violated: with skin = reach / 2 (1.2 mm for the 1.6 mm plate) the 135 m/s ribbon case builds
  // it 68 times in 13 003 cycles (tests/bench/bench_plate_impact 3.5 model). Stored as a dense
  // bucket grid over the covered cells (a per-cycle std::sort of a (key, segment) list costs
  // ~30 % of the plate-impact run): cells filled in ascending segment order, so each list has
  // the order of a sorted list's equal range.
  const double pre = 1.25 * reach;
  if (grid_stale(nodes, pre)) build_grid(nodes, h, pre, 0.5 * reach);

  for (Index i : touched_)
    for (int d = 0; d < 3; ++d) fc_now_[d][i] = 0.0;
  CycleSums sums;
  fsum_ = fnsum_ = ftsum_ = {0, 0, 0};
  fn_stick_ = fn_all_ = slip_w_ = 0.0;
  for (std::size_t k = 0; k < slaves_.size(); ++k) {
    const Index sn = slaves_[k];
    SlaveState& S = state_[k];
    const double xs[3] = {nodes.x[0][sn], nodes.x[1][sn], nodes.x[2][sn]};
    const Hit hit = find_segment(nodes, xs, pre);
    S.pen = 0.0;
    if (hit.seg < 0) {
      S.side = 0;
      S.ft[0] = S.ft[1] = S.ft[2] = 0.0;
      continue;
    }
    respond(k, nodes, xs, hit, dt, sums);
  }
  // Work of the contact forces on the nodes (trapezoidal, 6.5); the contact energy is its negative.
  double w = 0.0;
  for (Index i : touched_)
    for (int d = 0; d < 3; ++d) {
      nodes.f[d][i] += fc_now_[d][i];
      w += 0.5 * (fc_prev_[d][i] + fc_now_[d][i]) * nodes.v[d][i] * dt;
    }
  std::swap(fc_prev_, fc_now_);
  e_total_ -= w;
  e_fric_ += sums.w_fric;
  de.contact -= w;
  active_ = sums.active;
  spring_dt_ = sums.spring_dt;
}

}  // namespace calib::fe
