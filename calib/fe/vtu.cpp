#include "calib/fe/vtu.hpp"

#include "calib/io/atomic_file.hpp"

#include <charconv>
#include <cmath>
#include <iterator>
#include <string_view>
#include <stdexcept>

namespace calib::fe {

namespace {

// std::to_chars without a precision is the shortest text that reads back to the same double:
// exact and compact (calib_fe takes no formatting-library dependency for this).
template <class T> void append_number(std::string& s, T value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  s.append(buf, r.ptr);
}

template <class It> void append_values(std::string& s, It begin, It end) {
  int col = 0;
  for (It it = begin; it != end; ++it) {
    append_number(s, *it);
    s.push_back(++col % 12 == 0 ? '\n' : ' ');
  }
  s.push_back('\n');
}

void data_array(std::string& s, const char* type, const std::string& name, int ncomp,
                const std::vector<double>& v) {
  s += "<DataArray type=\"";
  s += type;
  s += "\" Name=\"" + name + "\" NumberOfComponents=\"" + std::to_string(ncomp) +
       "\" format=\"ascii\">\n";
  append_values(s, v.begin(), v.end());
  s += "</DataArray>\n";
}

// Pads a field side to `count` entries with zeros (a set that does not carry the field).
void pad(std::vector<double>& v, std::size_t count) {
  if (v.size() < count) v.resize(count, 0.0);
}

}  // namespace

void VtuFrame::add_hexes(std::span<const Index> conn) {
  if (conn.size() % 8 != 0)
    throw std::invalid_argument("VtuFrame: hex connectivity is not 8 per hex");
  hex_.insert(hex_.end(), conn.begin(), conn.end());
}

void VtuFrame::add_lines(std::span<const Index> conn) {
  if (conn.size() % 2 != 0)
    throw std::invalid_argument("VtuFrame: line connectivity is not 2 per line");
  line_.insert(line_.end(), conn.begin(), conn.end());
}

void VtuFrame::add_cables(const CableSet& cables) {
  const std::size_t before = line_count();
  // Create all three first: cell_field() may grow cell_ and move earlier fields.
  cell_field("stress", 6);
  cell_field("strain", 6);
  cell_field("cord_force", 1);
  auto& stress = cell_field("stress", 6);
  auto& strain = cell_field("strain", 6);
  auto& force = cell_field("cord_force", 1);
  pad(stress.line, 6 * before);
  pad(strain.line, 6 * before);
  pad(force.line, before);
  const auto& x = nodes_->x;
  for (std::size_t e = 0; e < cables.size(); ++e) {
    const Index a = cables.node1(e), b = cables.node2(e);
    line_.push_back(a);
    line_.push_back(b);
    double n[3] = {x[0][b] - x[0][a], x[1][b] - x[1][a], x[2][b] - x[2][a]};
    const double L = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& c : n) c = L > 0.0 ? c / L : 0.0;
    const double nn[6] = {n[0] * n[0], n[1] * n[1], n[2] * n[2],
                          n[0] * n[1], n[1] * n[2], n[0] * n[2]};
    const double sig = cables.stress(e), eps = cables.strain(e);
    for (double c : nn) stress.line.push_back(sig * c);
    for (double c : nn) strain.line.push_back(eps * c);
    force.line.push_back(cables.force(e));
  }
}

VtuFrame::CellField& VtuFrame::cell_field(const std::string& name, int components) {
  for (auto& f : cell_)
    if (f.name == name) {
      if (f.components != components)
        throw std::invalid_argument("VtuFrame: field " + name + " component count differs");
      return f;
    }
  cell_.push_back({name, components, {}, {}});
  return cell_.back();
}

VtuFrame::PointField& VtuFrame::point_field(const std::string& name, int components) {
  for (auto& f : point_)
    if (f.name == name) {
      if (f.components != components)
        throw std::invalid_argument("VtuFrame: field " + name + " component count differs");
      return f;
    }
  point_.push_back({name, components, {}});
  return point_.back();
}

void write_vtu(const std::filesystem::path& file, const VtuFrame& frame) {
  const Nodes& nodes = frame.nodes();
  const std::size_t np = nodes.size(), nh = frame.hex_count(), nl = frame.line_count();
  for (Index id : frame.hex_conn())
    if (id < 0 || static_cast<std::size_t>(id) >= np)
      throw std::runtime_error("write_vtu: hex node id out of range");
  for (Index id : frame.line_conn())
    if (id < 0 || static_cast<std::size_t>(id) >= np)
      throw std::runtime_error("write_vtu: line node id out of range");

  std::string s;
  s.reserve(64 * (np + nh + nl) + 4096);
  s += "<?xml version=\"1.0\"?>\n";
  s += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n";
  s += "<UnstructuredGrid>\n";
  s += "<Piece NumberOfPoints=\"" + std::to_string(np) + "\" NumberOfCells=\"" +
       std::to_string(nh + nl) + "\">\n";

  s += "<PointData Vectors=\"displacement\">\n";
  std::vector<double> buf(3 * np);
  for (std::size_t i = 0; i < np; ++i)
    for (int d = 0; d < 3; ++d) buf[3 * i + d] = nodes.x[d][i] - nodes.X[d][i];
  data_array(s, "Float64", "displacement", 3, buf);
  for (std::size_t i = 0; i < np; ++i)
    for (int d = 0; d < 3; ++d) buf[3 * i + d] = nodes.v[d][i];
  data_array(s, "Float64", "velocity", 3, buf);
  for (const auto& f : frame.point_fields()) {
    if (f.values.size() != np * static_cast<std::size_t>(f.components))
      throw std::runtime_error("write_vtu: point field " + f.name + " has the wrong size");
    data_array(s, "Float64", f.name, f.components, f.values);
  }
  s += "</PointData>\n";

  s += "<CellData>\n";
  for (const auto& f : frame.cell_fields()) {
    const auto nc = static_cast<std::size_t>(f.components);
    if (!f.hex.empty() && f.hex.size() != nh * nc)
      throw std::runtime_error("write_vtu: cell field " + f.name + " hex size");
    if (f.line.size() > nl * nc)
      throw std::runtime_error("write_vtu: cell field " + f.name + " line size");
    std::vector<double> v(nc * (nh + nl), 0.0);
    std::copy(f.hex.begin(), f.hex.end(), v.begin());
    std::copy(f.line.begin(), f.line.end(), v.begin() + static_cast<std::ptrdiff_t>(nc * nh));
    data_array(s, "Float64", f.name, f.components, v);
  }
  s += "</CellData>\n";

  s += "<Points>\n";
  const auto& P = frame.reference_points() ? nodes.X : nodes.x;
  for (std::size_t i = 0; i < np; ++i)
    for (int d = 0; d < 3; ++d) buf[3 * i + d] = P[d][i];
  data_array(s, "Float64", "Points", 3, buf);
  s += "</Points>\n";

  s += "<Cells>\n";
  s += "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  append_values(s, frame.hex_conn().begin(), frame.hex_conn().end());
  append_values(s, frame.line_conn().begin(), frame.line_conn().end());
  s += "</DataArray>\n";
  s += "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::vector<long long> offsets;
  offsets.reserve(nh + nl);
  for (std::size_t e = 0; e < nh; ++e) offsets.push_back(8 * static_cast<long long>(e + 1));
  for (std::size_t e = 0; e < nl; ++e)
    offsets.push_back(8 * static_cast<long long>(nh) + 2 * static_cast<long long>(e + 1));
  append_values(s, offsets.begin(), offsets.end());
  s += "</DataArray>\n";
  s += "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  std::vector<int> types(nh, kVtkHexahedron);
  types.resize(nh + nl, kVtkLine);
  append_values(s, types.begin(), types.end());
  s += "</DataArray>\n";
  s += "</Cells>\n";
  s += "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  io::write_file_atomically(file, s);
}

PvdSeries::PvdSeries(std::filesystem::path dir, std::string base)
    : dir_(std::move(dir)), base_(std::move(base)) {}

std::filesystem::path PvdSeries::add(double time, const VtuFrame& frame) {
  std::string num = std::to_string(times_.size());
  if (num.size() < 6) num.insert(0, 6 - num.size(), '0');
  const std::string name = base_ + "_" + num + ".vtu";
  const auto file = dir_ / name;
  write_vtu(file, frame);
  times_.push_back(time);
  files_.push_back(name);
  std::string s;
  s += "<?xml version=\"1.0\"?>\n";
  s += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (std::size_t k = 0; k < times_.size(); ++k) {
    s += "<DataSet timestep=\"";
    append_number(s, times_[k]);
    s += "\" group=\"\" part=\"0\" file=\"" + files_[k] + "\"/>\n";
  }
  s += "</Collection>\n</VTKFile>\n";
  io::write_file_atomically(pvd_path(), s);
  return file;
}

}  // namespace calib::fe
