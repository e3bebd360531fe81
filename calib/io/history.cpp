// Measured stretch histories; see history.hpp.
#include "calib/io/history.hpp"

#include <fmt/format.h>

namespace calib::io {

StretchHistory read_stretch_history(const std::filesystem::path& file, const NominalSpec& spec) {
  // The time column against the same ordinate as the stretch-stress read, so that both reads
  // check the same rows (ragged rows, numbers) and report the same lines.
  CurveSpec time_spec = nominal_columns(spec);
  time_spec.x = {"time"};
  time_spec.require_increasing_x = true;
  const Curve t = read_curve(file, time_spec);

  NominalSpec ns = spec;
  ns.require_increasing_x = false;  // the unloading branch returns
  const Curve c = read_nominal_curve(file, ns);

  StretchHistory h;
  h.path = c.path;
  h.time_ms = t.x;
  h.stretch = c.stretch();
  h.stress = c.y;
  h.lines = c.lines;
  h.conversion = c.meta.value("conversion", nlohmann::json::array());
  h.time_column = t.x_unit.empty() ? t.x_name : fmt::format("{} [{}]", t.x_name, t.x_unit);
  for (std::size_t k = 0; k < h.stretch.size(); ++k)
    if (!(h.stretch[k] > 0.0))
      throw InputError(
          c.path, h.lines[k], column_field(c.x_name, c.x_column), InputRule::bad_conversion,
          fmt::format("stretch {} is not positive (nominal strain <= -100 %)", h.stretch[k]));
  return h;
}

}  // namespace calib::io
