// Measurements shared by the explicit and the static path (see specimen_measures.hpp).
#include "specimens/specimen_measures.hpp"

#include <algorithm>
#include <cmath>

namespace calib::specimens::detail {

Curve quasi_static_curve(const Built& b, const std::vector<double>& c_time,
                         const std::vector<double>& c_disp, const std::vector<double>& c_force,
                         const std::vector<double>& c_cord, const std::vector<double>& c_support,
                         const std::vector<double>& c_ke) {
  std::vector<double> strain(c_disp.size()), stress(c_force.size());
  for (std::size_t i = 0; i < strain.size(); ++i) {
    strain[i] = c_disp[i] / b.gauge_length;
    stress[i] = c_force[i] / b.area0;
  }
  Curve curve;
  curve.columns = {{"strain", "strain", "-", strain},
                   {"stress", "stress", "MPa", stress},
                   {"force", "force", "N", c_force},
                   {"displacement", "displacement", "mm", c_disp},
                   {"time", "time", "ms", c_time}};
  if (is_tension(b.setup.test))
    curve.columns.push_back({"cord_force", "force", "N", c_cord});
  else
    curve.columns.push_back({"support_force", "force", "N", c_support});
  curve.columns.push_back({"kinetic_internal", "ratio", "-", c_ke});
  return curve;
}

void record_model(const Built& b, RunStats& st) {
  st.volume_fraction = b.volume_fraction;
  st.reduced_density = b.reduced_density;
  st.cord_angle_deg = b.cord_angle_deg;
  st.hexes = b.rubber->size();
  st.cables = b.cords ? b.cords->size() : 0;
  st.nodes = b.model.nodes().size();
  st.cord_length = b.cord_length;
  st.rubber_volume = b.rubber_volume;
  st.area0 = b.area0;
  st.gauge_length = b.gauge_length;
}

}  // namespace calib::specimens::detail
