// The 2x2x2 Gauss rule of the 8-node hex and its shape-function derivatives, shared by the
// explicit kernel (hex8.cpp) and the static path's element stiffness (hex8_stiffness.cpp), so
// that both integrate at the same points in the same order (docs/theory.md 4.1: trilinear
// shape functions, LS-DYNA node order). Internal to calib/fe.
#pragma once

namespace calib::fe::hex8_detail {

constexpr double kGauss = 0.57735026918962576451;  // 1/sqrt(3)
// Natural-coordinate signs of the 8 nodes, LS-DYNA order; Gauss point q sits at kSign[q] * kGauss.
constexpr int kSign[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                             {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

struct ShapeTable {
  double dN[8][8][3];  // [gauss point][node][d/dxi_j]
};
constexpr ShapeTable make_shape_table() {
  ShapeTable t{};
  for (int q = 0; q < 8; ++q)
    for (int a = 0; a < 8; ++a) {
      const double x[3] = {kSign[q][0] * kGauss, kSign[q][1] * kGauss, kSign[q][2] * kGauss};
      const double s[3] = {double(kSign[a][0]), double(kSign[a][1]), double(kSign[a][2])};
      t.dN[q][a][0] = 0.125 * s[0] * (1 + s[1] * x[1]) * (1 + s[2] * x[2]);
      t.dN[q][a][1] = 0.125 * s[1] * (1 + s[0] * x[0]) * (1 + s[2] * x[2]);
      t.dN[q][a][2] = 0.125 * s[2] * (1 + s[0] * x[0]) * (1 + s[1] * x[1]);
    }
  return t;
}
constexpr ShapeTable kShapeTable = make_shape_table();

}  // namespace calib::fe::hex8_detail
