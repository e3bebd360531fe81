// The plate's VTU frames (see plate_impact_vtu.hpp).
#include "validation/plate_impact_vtu.hpp"

#include <fmt/format.h>

namespace calib::specimens::detail {

// The plate as VTK_QUAD (9) cells: fe::VtuFrame writes hexes and lines only.
std::string plate_vtu(const PlateImpactModel& b) {
  const fe::Nodes& n = b.model.nodes();
  const fe::ShellSet& sh = *b.plate;
  std::string s;
  s += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n";
  s += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", b.plate_nodes.size(),
                   b.quads.size());
  std::vector<fe::Index> local(n.size(), -1);
  for (std::size_t k = 0; k < b.plate_nodes.size(); ++k)
    local[b.plate_nodes[k]] = static_cast<fe::Index>(k);
  s += "<PointData Vectors=\"displacement\">\n<DataArray type=\"Float64\" Name=\"displacement\" "
       "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (fe::Index i : b.plate_nodes)
    s += fmt::format("{:.6g} {:.6g} {:.6g}\n", n.x[0][i] - n.X[0][i], n.x[1][i] - n.X[1][i],
                     n.x[2][i] - n.X[2][i]);
  s += "</DataArray>\n</PointData>\n<CellData Scalars=\"plastic_strain_distal\">\n";
  for (int side : {-1, 1}) {
    s += fmt::format("<DataArray type=\"Float64\" Name=\"plastic_strain_{}\" format=\"ascii\">\n",
                     side < 0 ? "distal" : "near");
    for (std::size_t e = 0; e < sh.size(); ++e)
      s += fmt::format("{:.6g}\n", sh.surface_plastic_strain(static_cast<fe::Index>(e), side));
    s += "</DataArray>\n";
  }
  s += "<DataArray type=\"Float64\" Name=\"strain_distal\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (std::size_t e = 0; e < sh.size(); ++e) {
    const auto eps = sh.surface_strain(static_cast<fe::Index>(e), -1);
    s += fmt::format("{:.6g} {:.6g} {:.6g}\n", eps[0], eps[1], eps[2]);
  }
  s += "</DataArray>\n</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (fe::Index i : b.plate_nodes)
    s += fmt::format("{:.8g} {:.8g} {:.8g}\n", n.x[0][i], n.x[1][i], n.x[2][i]);
  s += "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (const auto& q : b.quads)
    s += fmt::format("{} {} {} {}\n", local[q[0]], local[q[1]], local[q[2]], local[q[3]]);
  s += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t e = 0; e < b.quads.size(); ++e) s += fmt::format("{}\n", 4 * (e + 1));
  s += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t e = 0; e < b.quads.size(); ++e) s += "9\n";
  s += "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return s;
}

std::string pvd(const std::vector<std::pair<double, std::string>>& frames) {
  std::string s =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, f] : frames)
    s += fmt::format("<DataSet timestep=\"{}\" file=\"{}\"/>\n", t, f);
  s += "</Collection>\n</VTKFile>\n";
  return s;
}

}  // namespace calib::specimens::detail
