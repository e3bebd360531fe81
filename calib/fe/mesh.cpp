#include "calib/fe/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace calib::fe {

namespace {
// Reference-configuration natural-coordinate signs of the 8 nodes (docs/theory.md 4.1).
constexpr int kSign[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                             {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
}  // namespace

NodeSet Block::face(Face f) const {
  NodeSet out;
  const int n[3] = {spec.nx, spec.ny, spec.nz};
  const int axis = static_cast<int>(f) / 2;
  const int at = static_cast<int>(f) % 2 == 0 ? 0 : n[axis];
  for (int k = 0; k <= spec.nz; ++k)
    for (int j = 0; j <= spec.ny; ++j)
      for (int i = 0; i <= spec.nx; ++i) {
        const int ijk[3] = {i, j, k};
        if (ijk[axis] == at) out.push_back(node(i, j, k));
      }
  return out;  // increasing ids by construction
}

NodeSet Block::all_nodes() const {
  NodeSet out(static_cast<std::size_t>(node_count()));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = first_node + static_cast<Index>(i);
  return out;
}

NodeSet Block::interior_nodes() const {
  NodeSet out;
  for (int k = 1; k < spec.nz; ++k)
    for (int j = 1; j < spec.ny; ++j)
      for (int i = 1; i < spec.nx; ++i) out.push_back(node(i, j, k));
  return out;
}

Block add_block(Nodes& nodes, const BlockSpec& spec) {
  if (spec.nx < 1 || spec.ny < 1 || spec.nz < 1 || !(spec.lx > 0) || !(spec.ly > 0) ||
      !(spec.lz > 0))
    throw std::invalid_argument("add_block: need nx, ny, nz >= 1 and positive lengths");
  Block b;
  b.spec = spec;
  b.first_node = static_cast<Index>(nodes.size());
  for (int k = 0; k <= spec.nz; ++k)
    for (int j = 0; j <= spec.ny; ++j)
      for (int i = 0; i <= spec.nx; ++i)
        nodes.add(spec.origin[0] + spec.lx * i / spec.nx, spec.origin[1] + spec.ly * j / spec.ny,
                  spec.origin[2] + spec.lz * k / spec.nz);
  b.hexes.reserve(static_cast<std::size_t>(spec.nx) * spec.ny * spec.nz);
  for (int k = 0; k < spec.nz; ++k)
    for (int j = 0; j < spec.ny; ++j)
      for (int i = 0; i < spec.nx; ++i) {
        Hex h;
        for (int a = 0; a < 8; ++a)
          h[a] = b.node(i + (kSign[a][0] + 1) / 2, j + (kSign[a][1] + 1) / 2,
                        k + (kSign[a][2] + 1) / 2);
        b.hexes.push_back(h);
      }
  return b;
}

void distort(Nodes& nodes, const NodeSet& which, double amplitude, std::uint32_t seed) {
  std::mt19937 gen(seed);
  // Explicit arithmetic instead of uniform_real_distribution: the same numbers on every
  // standard library, so a distorted test mesh is reproducible everywhere.
  auto uniform = [&] {
    return amplitude * (2.0 * (static_cast<double>(gen()) / 4294967295.0) - 1.0);
  };
  for (Index n : which)
    for (int d = 0; d < 3; ++d) {
      const double du = uniform();
      nodes.X[d][n] += du;
      nodes.x[d][n] += du;
    }
}

void map_nodes(Nodes& nodes, const NodeSet& which,
               const std::function<std::array<double, 3>(std::array<double, 3>)>& map) {
  for (Index n : which) {
    const auto p = map({nodes.X[0][n], nodes.X[1][n], nodes.X[2][n]});
    for (int d = 0; d < 3; ++d) {
      nodes.x[d][n] += p[d] - nodes.X[d][n];
      nodes.X[d][n] = p[d];
    }
  }
}

NodeSet select_nodes(const Nodes& nodes, const std::function<bool(double, double, double)>& pred) {
  NodeSet out;
  for (std::size_t n = 0; n < nodes.size(); ++n)
    if (pred(nodes.X[0][n], nodes.X[1][n], nodes.X[2][n])) out.push_back(static_cast<Index>(n));
  return out;
}

NodeSet merge(NodeSet a, const NodeSet& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return a;
}

NodeSet nodes_of(const HexConnectivity& hexes) {
  NodeSet out;
  out.reserve(hexes.size() * 8);
  for (const Hex& h : hexes) out.insert(out.end(), h.begin(), h.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

double hex_volume(const Nodes& nodes, const Hex& h, bool current) {
  const auto& c = current ? nodes.x : nodes.X;
  const double g = 1.0 / std::sqrt(3.0);
  double vol = 0.0;
  for (int q = 0; q < 8; ++q) {
    const double xi[3] = {kSign[q][0] * g, kSign[q][1] * g, kSign[q][2] * g};
    double J[3][3] = {};
    for (int a = 0; a < 8; ++a) {
      const double s[3] = {double(kSign[a][0]), double(kSign[a][1]), double(kSign[a][2])};
      const double dN[3] = {0.125 * s[0] * (1 + s[1] * xi[1]) * (1 + s[2] * xi[2]),
                            0.125 * s[1] * (1 + s[0] * xi[0]) * (1 + s[2] * xi[2]),
                            0.125 * s[2] * (1 + s[0] * xi[0]) * (1 + s[1] * xi[1])};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) J[i][j] += c[i][h[a]] * dN[j];
    }
    vol += J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
           J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
           J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
  }
  return vol;  // weights are 1 for the 2-point rule
}

}  // namespace calib::fe
