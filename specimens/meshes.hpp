// Meshes of the virtual specimens that the structured block of calib/fe/mesh.hpp does not give:
// the O-grid hex mesh of the 25 mm compression cylinder ([KM07] §3, Fig. 3a, Fig. 8), and the
// layer heights of the cord layers (equal z spacing, §3 / Fig. 2a).
#pragma once

#include "calib/fe/mesh.hpp"
#include "calib/fe/nodes.hpp"

#include <vector>

namespace calib::specimens {

struct CylinderMesh {
  fe::HexConnectivity hexes;  // LS-DYNA node order, positive Jacobian
  fe::NodeSet bottom, top, all;
  double radius = 0.0, height = 0.0;
  double section_area = 0.0;  // of the polygonal mesh section (slightly below pi R^2)
};

// O-grid: a central square of nc x nc cells (half-width square_ratio * R) and four ring blocks
// of nc x nr cells blending each square edge into a quarter of the circle; nz cells in z.
// 4 nc cells around the circumference.
CylinderMesh add_cylinder(fe::Nodes& nodes, double radius, double height, int nc, int nr, int nz,
                          double square_ratio = 0.55);

// Heights of n equally spaced cord layers in a thickness h: z_l = h (l + 1/2) / n.
std::vector<double> layer_heights(double h, int n);
// Node planes (0..nz) nearest to those heights for shared-node cords (distinct; floor(x + 1/2)).
std::vector<int> layer_planes(int nz, int n);

}  // namespace calib::specimens
