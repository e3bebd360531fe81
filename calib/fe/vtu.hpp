// ParaView output: one VTK XML UnstructuredGrid file (.vtu, ASCII) per frame plus a .pvd
// collection indexing the frames by time. Hexes are VTK_HEXAHEDRON (12) in LS-DYNA / VTK corner
// order, cables VTK_LINE (3). Every file is written by calib/io/atomic_file.hpp (a temporary
// beside it, fsync'ed, renamed into place), so a reader (ParaView polling a running job) never
// sees a half-written file.
//
// Point data: displacement (x - X) and velocity always, plus any extra point fields. Cell data:
// named fields with a value per hex and per line (a side left empty is written as zeros), e.g.
// "stress" (6 components, Voigt order 11 22 33 12 23 13 = VTK's symmetric-tensor order XX YY
// ZZ XY YZ XZ), "strain", "cord_force". add_cables() fills those three for the lines.
//
// Example:
//   PvdSeries series("out/tension", "tension_x");
//   VtuFrame frame(nodes);
//   frame.add_hexes(hex_conn);
//   frame.set_hex_field("stress", rubber.element_cauchy(nodes));  // 6 per hex, from the hex set
//   frame.add_cables(cords);                           // lines + stress/strain/cord_force
//   series.add(t, frame);                              // out/tension/tension_x_000000.vtu +
//   tension_x.pvd
#pragma once

#include "calib/fe/cable.hpp"
#include "calib/fe/nodes.hpp"

#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace calib::fe {

inline constexpr int kVtkLine = 3;
inline constexpr int kVtkHexahedron = 12;

class VtuFrame {
 public:
  struct CellField {
    std::string name;
    int components = 1;
    std::vector<double> hex;   // components per hex, or empty (zeros)
    std::vector<double> line;  // components per line, or empty (zeros)
  };
  struct PointField {
    std::string name;
    int components = 1;
    std::vector<double> values;  // components per node
  };

  explicit VtuFrame(const Nodes& nodes) : nodes_(&nodes) {}

  // Points at the current coordinates x (default) or the reference X (then warp by displacement).
  void use_reference_points(bool on) { reference_points_ = on; }

  void add_hexes(std::span<const Index> conn);  // 8 ids per hex
  void add_lines(std::span<const Index> conn);  // 2 ids per line
  // Appends the cables as lines with cell data stress = (F/CA) n (x) n, strain = eps n (x) n
  // (engineering, on L0'), cord_force = F (N), from the set's last add_forces().
  void add_cables(const CableSet& cables);

  // Finds or creates a cell field (components must match an existing one). The reference is
  // valid until the next field is created.
  CellField& cell_field(const std::string& name, int components);
  PointField& point_field(const std::string& name, int components);
  // Per-hex values in the element sets' output form, e.g. HexSet::element_cauchy():
  //   frame.set_hex_field("stress", rubber.element_cauchy(nodes));
  template <std::size_t N>
  void set_hex_field(const std::string& name, const std::vector<std::array<double, N>>& values) {
    auto& f = cell_field(name, static_cast<int>(N));
    f.hex.clear();
    for (const auto& v : values) f.hex.insert(f.hex.end(), v.begin(), v.end());
  }
  void set_hex_field(const std::string& name, const std::vector<double>& values) {
    cell_field(name, 1).hex = values;
  }

  std::size_t hex_count() const { return hex_.size() / 8; }
  std::size_t line_count() const { return line_.size() / 2; }
  const Nodes& nodes() const { return *nodes_; }
  bool reference_points() const { return reference_points_; }
  const std::vector<Index>& hex_conn() const { return hex_; }
  const std::vector<Index>& line_conn() const { return line_; }
  const std::vector<CellField>& cell_fields() const { return cell_; }
  const std::vector<PointField>& point_fields() const { return point_; }

 private:
  const Nodes* nodes_;  // not owned: a frame is written right after it is filled
  bool reference_points_ = false;
  std::vector<Index> hex_, line_;
  std::vector<CellField> cell_;
  std::vector<PointField> point_;
};

// Writes one .vtu (atomically). Throws std::runtime_error on I/O failure or inconsistent sizes.
void write_vtu(const std::filesystem::path& file, const VtuFrame& frame);

// A time series: frames <dir>/<base>_NNNNNN.vtu and the index <dir>/<base>.pvd, rewritten
// (atomically) after every frame so it is always complete.
class PvdSeries {
 public:
  PvdSeries(std::filesystem::path dir, std::string base);
  std::filesystem::path add(double time, const VtuFrame& frame);
  std::filesystem::path pvd_path() const { return dir_ / (base_ + ".pvd"); }
  std::size_t size() const { return times_.size(); }

 private:
  std::filesystem::path dir_;
  std::string base_;
  std::vector<double> times_;
  std::vector<std::string> files_;
};

}  // namespace calib::fe
