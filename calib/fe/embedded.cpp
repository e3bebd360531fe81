#include "calib/fe/embedded.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace calib::fe {

namespace {
// Corner natural coordinates in LS-DYNA / VTK order.
constexpr std::array<std::array<double, 3>, 8> kCorner{{{-1, -1, -1},
                                                        {1, -1, -1},
                                                        {1, 1, -1},
                                                        {-1, 1, -1},
                                                        {-1, -1, 1},
                                                        {1, -1, 1},
                                                        {1, 1, 1},
                                                        {-1, 1, 1}}};

// Uniform bucket grid over hex bounding boxes: a node only tries the hexes of its own cell.
struct BucketGrid {
  std::array<double, 3> lo{}, h{};
  std::array<int, 3> n{};
  std::vector<std::vector<Index>> cells;

  int cell_index(int i, int j, int k) const { return (k * n[1] + j) * n[0] + i; }
  int clampi(double c, int d) const {
    const int i = static_cast<int>(std::floor((c - lo[d]) / h[d]));
    return std::clamp(i, 0, n[d] - 1);
  }
};
}  // namespace

std::array<double, 8> hex_shape(const std::array<double, 3>& xi) {
  std::array<double, 8> N{};
  for (int I = 0; I < 8; ++I)
    N[I] = 0.125 * (1 + kCorner[I][0] * xi[0]) * (1 + kCorner[I][1] * xi[1]) *
           (1 + kCorner[I][2] * xi[2]);
  return N;
}

std::array<std::array<double, 3>, 8> hex_shape_derivatives(const std::array<double, 3>& xi) {
  std::array<std::array<double, 3>, 8> dN{};
  for (int I = 0; I < 8; ++I) {
    const double a = 1 + kCorner[I][0] * xi[0], b = 1 + kCorner[I][1] * xi[1],
                 c = 1 + kCorner[I][2] * xi[2];
    dN[I] = {0.125 * kCorner[I][0] * b * c, 0.125 * kCorner[I][1] * a * c,
             0.125 * kCorner[I][2] * a * b};
  }
  return dN;
}

bool trilinear_natural_coordinates(const std::array<std::array<double, 3>, 8>& Xc,
                                   const std::array<double, 3>& p, std::array<double, 3>& xi,
                                   int max_iterations) {
  // Scales for the residual test: the longest bounding-box edge, and the largest coordinate
  // magnitude, because r = p - sum N_I X_I cannot fall below the round-off of the coordinates
  // themselves (~8 eps max|X|): a 1 mm element 73 mm from the origin has a floor of ~1e-13 mm,
  // above 1e-14 x its size, so the test must allow it (found on the halved tension_y mesh,
  // whose embedded cord nodes near y = 72.7 mm were all rejected as lying in no hex).
  double size = 0.0, magnitude = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
  for (int d = 0; d < 3; ++d) {
    double mn = Xc[0][d], mx = Xc[0][d];
    for (const auto& X : Xc)
      mn = std::min(mn, X[d]), mx = std::max(mx, X[d]),
      magnitude = std::max(magnitude, std::abs(X[d]));
    size = std::max(size, mx - mn);
  }
  if (!(size > 0.0)) return false;
  const double r_tol = 1e-14 * size + 32.0 * std::numeric_limits<double>::epsilon() * magnitude;
  xi = {0.0, 0.0, 0.0};
  for (int it = 0; it < max_iterations; ++it) {
    const auto N = hex_shape(xi);
    const auto dN = hex_shape_derivatives(xi);
    Eigen::Vector3d r = Eigen::Vector3d(p[0], p[1], p[2]);
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (int I = 0; I < 8; ++I)
      for (int d = 0; d < 3; ++d) {
        r[d] -= N[I] * Xc[I][d];
        for (int q = 0; q < 3; ++q) J(d, q) += Xc[I][d] * dN[I][q];
      }
    if (r.norm() <= r_tol) return true;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(J);
    if (!lu.isInvertible()) return false;
    const Eigen::Vector3d dxi = lu.solve(r);
    for (int q = 0; q < 3; ++q) xi[q] += dxi[q];
    // A point far outside this hex: Newton on the trilinear map may wander; give up early.
    if (std::abs(xi[0]) > 10 || std::abs(xi[1]) > 10 || std::abs(xi[2]) > 10) return false;
    if (dxi.lpNorm<Eigen::Infinity>() < 1e-15) return true;
  }
  return false;
}

EmbeddedCords::EmbeddedCords(const Nodes& nodes, std::span<const Index> hex_conn,
                             std::span<const Index> embedded_nodes)
    : EmbeddedCords(nodes, hex_conn, embedded_nodes, Options{}) {}

EmbeddedCords::EmbeddedCords(const Nodes& nodes, std::span<const Index> hex_conn,
                             std::span<const Index> embedded_nodes, Options options) {
  if (hex_conn.size() % 8 != 0)
    throw std::invalid_argument("EmbeddedCords: hex connectivity is not 8 per hex");
  const std::size_t nhex = hex_conn.size() / 8;
  const auto nn = static_cast<Index>(nodes.size());
  slot_.assign(nodes.size(), -1);
  std::vector<char> is_hex_node(nodes.size(), 0);
  for (Index id : hex_conn) {
    if (id < 0 || id >= nn) throw std::invalid_argument("EmbeddedCords: hex node id out of range");
    is_hex_node[id] = 1;
  }
  if (nhex == 0 && !embedded_nodes.empty())
    throw std::runtime_error("EmbeddedCords: no host hexes");

  // Bucket grid: cell size = the mean hex bounding-box edge (a handful of hexes per cell).
  std::vector<std::array<double, 6>> box(nhex);
  BucketGrid g;
  std::array<double, 3> glo{1e300, 1e300, 1e300}, ghi{-1e300, -1e300, -1e300};
  double mean_edge = 0.0;
  for (std::size_t e = 0; e < nhex; ++e) {
    auto& bx = box[e];
    bx = {1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
    for (int I = 0; I < 8; ++I) {
      const Index id = hex_conn[8 * e + I];
      for (int d = 0; d < 3; ++d) {
        bx[d] = std::min(bx[d], nodes.X[d][id]);
        bx[3 + d] = std::max(bx[3 + d], nodes.X[d][id]);
      }
    }
    for (int d = 0; d < 3; ++d) {
      glo[d] = std::min(glo[d], bx[d]);
      ghi[d] = std::max(ghi[d], bx[3 + d]);
      mean_edge += (bx[3 + d] - bx[d]) / (3.0 * static_cast<double>(nhex));
    }
  }
  for (int d = 0; d < 3; ++d) {
    const double span = ghi[d] - glo[d];
    g.n[d] = std::clamp(static_cast<int>(span / std::max(mean_edge, 1e-300)), 1, 256);
    g.lo[d] = glo[d];
    g.h[d] = span > 0 ? span / g.n[d] : 1.0;
  }
  if (nhex > 0) g.cells.resize(static_cast<std::size_t>(g.n[0]) * g.n[1] * g.n[2]);
  for (std::size_t e = 0; e < nhex; ++e) {
    const auto& bx = box[e];
    // Pad by the acceptance tolerance so boundary points find every candidate.
    std::array<int, 3> a{}, b{};
    for (int d = 0; d < 3; ++d) {
      const double pad = options.tolerance * (bx[3 + d] - bx[d] + mean_edge);
      a[d] = g.clampi(bx[d] - pad, d);
      b[d] = g.clampi(bx[3 + d] + pad, d);
    }
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i)
          g.cells[g.cell_index(i, j, k)].push_back(static_cast<Index>(e));
  }

  for (Index id : embedded_nodes) {
    if (id < 0 || id >= nn)
      throw std::invalid_argument("EmbeddedCords: embedded node id out of range");
    if (is_hex_node[id])
      throw std::invalid_argument("EmbeddedCords: node " + std::to_string(id) + " is a hex node");
    if (slot_[id] >= 0)
      throw std::invalid_argument("EmbeddedCords: node " + std::to_string(id) + " listed twice");
    const std::array<double, 3> p{nodes.X[0][id], nodes.X[1][id], nodes.X[2][id]};
    const auto& cell =
        g.cells[g.cell_index(g.clampi(p[0], 0), g.clampi(p[1], 1), g.clampi(p[2], 2))];
    Index best = -1;
    double best_norm = 1e300;
    std::array<double, 3> best_xi{};
    for (Index e : cell) {
      const auto& bx = box[e];
      bool in_box = true;
      for (int d = 0; d < 3; ++d) {
        const double pad = options.tolerance * (bx[3 + d] - bx[d] + mean_edge);
        in_box = in_box && p[d] >= bx[d] - pad && p[d] <= bx[3 + d] + pad;
      }
      if (!in_box) continue;
      std::array<std::array<double, 3>, 8> Xc{};
      for (int I = 0; I < 8; ++I)
        for (int d = 0; d < 3; ++d) Xc[I][d] = nodes.X[d][hex_conn[8 * e + I]];
      std::array<double, 3> xi{};
      if (!trilinear_natural_coordinates(Xc, p, xi)) continue;
      const double nrm = std::max({std::abs(xi[0]), std::abs(xi[1]), std::abs(xi[2])});
      // 3.4 step 1: accept |xi_i| <= 1 + tol; on a shared face keep the most interior host
      // (deterministic, and the interpolation is the same from either side).
      if (nrm <= 1.0 + options.tolerance && nrm < best_norm) {
        best = e;
        best_norm = nrm;
        best_xi = xi;
      }
    }
    if (best < 0) {
      std::ostringstream msg;
      msg << "EmbeddedCords: node " << id << " at (" << p[0] << ", " << p[1] << ", " << p[2]
          << ") mm lies in no hex";
      throw std::runtime_error(msg.str());
    }
    slot_[id] = static_cast<Index>(node_.size());
    node_.push_back(id);
    host_.push_back(best);
    xi_.push_back(best_xi);
    N_.push_back(hex_shape(best_xi));
    std::array<Index, 8> hn{};
    for (int I = 0; I < 8; ++I) hn[I] = hex_conn[8 * best + I];
    host_nodes_.push_back(hn);
  }
}

void EmbeddedCords::couple(const CableSet& cables) {
  for (std::size_t e = 0; e < cables.size(); ++e) {
    const Index a = cables.node1(e), b = cables.node2(e);
    const bool ea = a < static_cast<Index>(slot_.size()) && slot_[a] >= 0;
    const bool eb = b < static_cast<Index>(slot_.size()) && slot_[b] >= 0;
    if (ea || eb) cables_.push_back({a, b, cables.max_stiffness(e)});
  }
}

void EmbeddedCords::transfer_mass(std::vector<double>& m) const {
  for (std::size_t b = 0; b < size(); ++b) {
    const double mb = m[node_[b]];
    for (int I = 0; I < 8; ++I) m[host_nodes_[b][I]] += N_[b][I] * mb;
    m[node_[b]] = 0.0;
  }
}

void EmbeddedCords::transfer_forces(Nodes& nodes) const {
  for (std::size_t b = 0; b < size(); ++b) {
    const Index id = node_[b];
    for (int d = 0; d < 3; ++d) {
      const double fb = nodes.f[d][id];
      for (int I = 0; I < 8; ++I) nodes.f[d][host_nodes_[b][I]] += N_[b][I] * fb;
      nodes.f[d][id] = 0.0;
    }
  }
}

void EmbeddedCords::constrain_velocity(Nodes& nodes, double /*t*/, double /*dt*/,
                                       EnergyIncrement& /*de*/) {
  // 3.4 step 3; a holonomic constraint with consistent transfer does no work (step 4).
  interpolate_velocity(nodes);
}

void EmbeddedCords::interpolate_velocity(Nodes& nodes) const {
  for (std::size_t b = 0; b < size(); ++b)
    for (int d = 0; d < 3; ++d) {
      double s = 0.0;
      for (int I = 0; I < 8; ++I) s += N_[b][I] * nodes.v[d][host_nodes_[b][I]];
      nodes.v[d][node_[b]] = s;
    }
}

void EmbeddedCords::constrain_position(Nodes& nodes) const {
  for (std::size_t b = 0; b < size(); ++b)
    for (int d = 0; d < 3; ++d) {
      double s = 0.0;
      for (int I = 0; I < 8; ++I) s += N_[b][I] * nodes.x[d][host_nodes_[b][I]];
      nodes.x[d][node_[b]] = s;
    }
}

void EmbeddedCords::sync(Nodes& nodes) const {
  interpolate_velocity(nodes);
  constrain_position(nodes);
}

int EmbeddedCords::stencil(Index n, std::array<Index, 8>& ids, std::array<double, 8>& w) const {
  if (n < static_cast<Index>(slot_.size()) && slot_[n] >= 0) {
    ids = host_nodes_[slot_[n]];
    w = N_[slot_[n]];
    return 8;
  }
  ids[0] = n;
  w[0] = 1.0;
  return 1;
}

double EmbeddedCords::stable_dt(const Nodes& nodes) const {
  double dt = 1e300;
  for (const auto& c : cables_) {
    if (!(c.K > 0.0)) continue;
    std::array<Index, 8> ia{}, ib{};
    std::array<double, 8> wa{}, wb{};
    const int na = stencil(c.a, ia, wa), nb = stencil(c.b, ib, wb);
    // Union of the two stencils with weight difference w_a - w_b.
    std::array<Index, 16> id{};
    std::array<double, 16> dw{};
    int n = 0;
    for (int i = 0; i < na; ++i) id[n] = ia[i], dw[n++] = wa[i];
    for (int j = 0; j < nb; ++j) {
      int k = 0;
      while (k < n && id[k] != ib[j]) ++k;
      if (k == n) id[n] = ib[j], dw[n++] = 0.0;
      dw[k] -= wb[j];
    }
    double inv_m = 0.0;
    for (int k = 0; k < n; ++k)
      if (nodes.m[id[k]] > 0.0) inv_m += dw[k] * dw[k] / nodes.m[id[k]];
    if (inv_m > 0.0) dt = std::min(dt, 2.0 / std::sqrt(c.K * inv_m));
  }
  return dt;
}

StraightCords make_straight_cords(Nodes& nodes, CableSet& cables, const StraightCordLayout& L) {
  if (!(L.spacing > 0.0) || !(L.node_spacing > 0.0))
    throw std::invalid_argument("make_straight_cords: spacings must be > 0");
  StraightCords out;
  out.first_cable = cables.size();
  const double c = std::cos(L.angle), s = std::sin(L.angle);
  // Line family {x : q . x = r} with q = (-s, c) the in-plane normal, t = (c, s) the direction.
  const double cx = 0.5 * (L.lo[0] + L.hi[0]), cy = 0.5 * (L.lo[1] + L.hi[1]);
  const double r0 = -s * cx + c * cy + L.phase;
  double rmin = 1e300, rmax = -1e300;
  for (double x : {L.lo[0], L.hi[0]})
    for (double y : {L.lo[1], L.hi[1]}) {
      const double r = -s * x + c * y;
      rmin = std::min(rmin, r), rmax = std::max(rmax, r);
    }
  const double scale = std::max(L.hi[0] - L.lo[0], L.hi[1] - L.lo[1]);
  const double eps = 1e-12 * scale;
  const long mlo = static_cast<long>(std::ceil((rmin - r0) / L.spacing));
  const long mhi = static_cast<long>(std::floor((rmax - r0) / L.spacing));
  for (double z : L.z) {
    if (z < L.lo[2] - eps || z > L.hi[2] + eps)
      throw std::invalid_argument("make_straight_cords: z outside the box");
    for (long m = mlo; m <= mhi; ++m) {
      const double r = r0 + static_cast<double>(m) * L.spacing;
      // Point on the line nearest the origin, then clip p0 + u t to the rectangle (Liang-Barsky).
      const double px = -s * r, py = c * r;
      double u0 = -1e300, u1 = 1e300;
      bool empty = false;
      auto clip = [&](double p, double dir, double lo, double hi) {
        if (std::abs(dir) < 1e-15) {
          if (p < lo - eps || p > hi + eps) empty = true;
          return;
        }
        double a = (lo - p) / dir, b = (hi - p) / dir;
        if (a > b) std::swap(a, b);
        u0 = std::max(u0, a), u1 = std::min(u1, b);
      };
      clip(px, c, L.lo[0], L.hi[0]);
      clip(py, s, L.lo[1], L.hi[1]);
      if (empty || !(u1 - u0 > eps)) continue;  // misses the box or touches a corner only
      const double len = u1 - u0;
      const int nseg = std::max(1, static_cast<int>(std::ceil(len / L.node_spacing - 1e-9)));
      Index prev = -1;
      for (int i = 0; i <= nseg; ++i) {
        const double u = u0 + len * i / nseg;
        // Clamp to the box so roundoff never places a boundary node outside its host.
        const double x = std::clamp(px + u * c, L.lo[0], L.hi[0]);
        const double y = std::clamp(py + u * s, L.lo[1], L.hi[1]);
        const Index id = nodes.add(x, y, z);
        out.nodes.push_back(id);
        if (prev >= 0) cables.add(nodes, prev, id);
        prev = id;
      }
      ++out.cord_count;
    }
  }
  out.cable_count = cables.size() - out.first_cable;
  return out;
}

}  // namespace calib::fe
