#include "specimens/meshes.hpp"

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace calib::specimens {

CylinderMesh add_cylinder(fe::Nodes& nodes, double radius, double height, int nc, int nr, int nz,
                          double square_ratio) {
  if (nc < 1 || nr < 1 || nz < 1 || !(radius > 0) || !(height > 0) ||
      !(square_ratio > 0 && square_ratio < 0.75))
    throw std::invalid_argument("add_cylinder: bad dimensions or cell counts");
  // 2-D nodes, merged where patches meet (quantised coordinates as the key).
  std::vector<std::array<double, 2>> p2;
  std::map<std::pair<long long, long long>, int> index;
  auto node2 = [&](double x, double y) {
    const auto key = std::make_pair(std::llround(x * 1e6), std::llround(y * 1e6));
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    p2.push_back({x, y});
    index.emplace(key, static_cast<int>(p2.size() - 1));
    return static_cast<int>(p2.size() - 1);
  };
  std::vector<std::array<int, 4>> quads;
  const double a = square_ratio * radius;
  // Central square.
  {
    std::vector<int> id((nc + 1) * (nc + 1));
    for (int j = 0; j <= nc; ++j)
      for (int i = 0; i <= nc; ++i)
        id[i + (nc + 1) * j] = node2(-a + 2 * a * i / nc, -a + 2 * a * j / nc);
    for (int j = 0; j < nc; ++j)
      for (int i = 0; i < nc; ++i)
        quads.push_back({id[i + (nc + 1) * j], id[i + 1 + (nc + 1) * j],
                         id[i + 1 + (nc + 1) * (j + 1)], id[i + (nc + 1) * (j + 1)]});
  }
  // Ring patches: side s of the square (rotated by s * 90 deg) blended into the arc
  // phi in [-45, 45] deg + s * 90 deg, linearly in the radial index.
  for (int s = 0; s < 4; ++s) {
    const double rot = s * std::numbers::pi / 2;
    const double c = std::cos(rot), sn = std::sin(rot);
    std::vector<int> id((nc + 1) * (nr + 1));
    for (int w = 0; w <= nr; ++w)
      for (int u = 0; u <= nc; ++u) {
        const double sx = a, sy = -a + 2 * a * u / nc;
        const double phi = -std::numbers::pi / 4 + std::numbers::pi / 2 * u / nc;
        const double cx = radius * std::cos(phi), cy = radius * std::sin(phi);
        const double t = static_cast<double>(w) / nr;
        const double x = sx + t * (cx - sx), y = sy + t * (cy - sy);
        id[u + (nc + 1) * w] = node2(c * x - sn * y, sn * x + c * y);
      }
    for (int w = 0; w < nr; ++w)
      for (int u = 0; u < nc; ++u)
        quads.push_back({id[u + (nc + 1) * w], id[u + (nc + 1) * (w + 1)],
                         id[u + 1 + (nc + 1) * (w + 1)], id[u + 1 + (nc + 1) * w]});
  }
  // Counter-clockwise seen from +z (LS-DYNA order, bottom face first).
  CylinderMesh mesh;
  mesh.radius = radius;
  mesh.height = height;
  for (auto& q : quads) {
    double area2 = 0;
    for (int k = 0; k < 4; ++k) {
      const auto& A = p2[q[k]];
      const auto& B = p2[q[(k + 1) % 4]];
      area2 += A[0] * B[1] - B[0] * A[1];
    }
    if (area2 < 0) std::swap(q[1], q[3]);
    mesh.section_area += 0.5 * std::abs(area2);
  }
  const auto n2 = static_cast<fe::Index>(p2.size());
  const fe::Index first = static_cast<fe::Index>(nodes.size());
  for (int k = 0; k <= nz; ++k)
    for (const auto& p : p2) {
      const fe::Index id = nodes.add(p[0], p[1], height * k / nz);
      mesh.all.push_back(id);
      if (k == 0) mesh.bottom.push_back(id);
      if (k == nz) mesh.top.push_back(id);
    }
  for (int k = 0; k < nz; ++k)
    for (const auto& q : quads) {
      fe::Hex h{};
      for (int m = 0; m < 4; ++m) {
        h[m] = first + q[m] + n2 * k;
        h[m + 4] = first + q[m] + n2 * (k + 1);
      }
      mesh.hexes.push_back(h);
    }
  return mesh;
}

std::vector<double> layer_heights(double h, int n) {
  std::vector<double> z;
  for (int l = 0; l < n; ++l) z.push_back(h * (l + 0.5) / n);
  return z;
}

std::vector<int> layer_planes(int nz, int n) {
  if (n > nz + 1) throw std::invalid_argument("more cord layers than node planes");
  std::vector<int> k;
  for (int l = 0; l < n; ++l) {
    int kl = static_cast<int>(std::floor(nz * (l + 0.5) / n + 0.5));
    if (!k.empty() && kl <= k.back()) kl = k.back() + 1;
    if (kl > nz) throw std::invalid_argument("cord layers do not fit the node planes");
    k.push_back(kl);
  }
  return k;
}

}  // namespace calib::specimens
