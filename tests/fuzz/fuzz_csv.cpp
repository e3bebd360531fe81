// libFuzzer target: the curve CSV reader (calib/io/csv.hpp parse_curve), its metadata JSON
// (parse_json_text) and the test-machine conversion to nominal stress-strain
// (calib/io/nominal.hpp to_nominal), all in memory.
//
// Input: the CSV text, optionally followed by a line "#%meta" and then the metadata JSON
// (what read_curve would find in x.csv.json). The marker starts with '#' so that a seed that
// is a plain CSV file stays a valid input, and the fuzzer can splice it like any comment.
//
// Checked: fuzz_contract.hpp (parse or throw InputError / std::invalid_argument), and for a
// curve that parsed, what csv.hpp promises its callers: as many x as y as source lines, at least
// min_points, every value finite (NaN/inf are an InputRule::not_finite), the abscissa strictly
// increasing when asked; to_nominal keeps the point count and gives finite values.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "calib/io/csv.hpp"
#include "calib/io/nominal.hpp"
#include "fuzz_contract.hpp"

namespace {

using calib::fuzz::expect_input_contract;
using calib::fuzz::finding;
using calib::io::Curve;
using calib::io::CurveSpec;

constexpr std::string_view kMetaMarker = "\n#%meta\n";

void check_curve(const char* step, const Curve& c, const CurveSpec& spec) {
  if (c.x.size() != c.y.size() || c.x.size() != c.lines.size())
    finding(step, "x, y and lines differ in size");
  if (c.x.size() < spec.min_points) finding(step, "fewer points than min_points");
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i]))
      finding(step, "non-finite value at point " + std::to_string(i) + " (line " +
                        std::to_string(c.lines[i]) + ")");
    if (spec.require_increasing_x && i > 0 && !(c.x[i] > c.x[i - 1]))
      finding(step, "abscissa not strictly increasing");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t k = input.find(kMetaMarker);
  const std::string_view csv = input.substr(0, k);

  std::optional<nlohmann::json> meta;
  if (k != std::string_view::npos) {
    const std::string text(input.substr(k + kMetaMarker.size()));
    if (!expect_input_contract("parse_json_text", [&] {
          meta = calib::io::parse_json_text(text, "fuzz.csv.json", "");
        }))
      return 0;  // read_curve stops at a bad metadata file too
  }

  // The default selection (stretch|strain vs stress), as calib fit's experiments read them.
  const CurveSpec plain;
  expect_input_contract("parse_curve", [&] {
    const Curve c = calib::io::parse_curve(csv, "fuzz.csv", plain, meta, "fuzz.csv.json");
    check_curve("parse_curve", c, plain);
    (void)c.stretch();  // InputError(wrong_quantity) for a non-strain abscissa is fine
  });

  // The test-machine path (calib fit-curve, inspect): any strain/displacement vs
  // stress/force column, converted to nominal; once from the metadata alone, once with the
  // CLI overrides (--gauge-length, --area, --mode) and without the monotonicity rule.
  calib::io::NominalSpec from_meta;
  calib::io::NominalSpec overrides;
  overrides.gauge_length_mm = 25.0;
  overrides.area_mm2 = 4.0;
  overrides.mode = "uniaxial";
  overrides.min_points = 1;
  overrides.require_increasing_x = false;
  for (const auto* ns : {&from_meta, &overrides}) {
    const CurveSpec spec = calib::io::nominal_columns(*ns);
    expect_input_contract("parse_curve + to_nominal", [&] {
      Curve raw = calib::io::parse_curve(csv, "fuzz.csv", spec, meta, "fuzz.csv.json");
      check_curve("parse_curve (nominal columns)", raw, spec);
      const std::size_t n = raw.x.size();
      const Curve c = calib::io::to_nominal(std::move(raw), *ns);
      if (c.x.size() != n || c.y.size() != n) finding("to_nominal", "point count changed");
      for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i]))
          finding("to_nominal", "non-finite value at point " + std::to_string(i));
    });
  }
  return 0;
}
