// The quasi-static guard (see quasi_static.hpp and the limits' measured margins there).
#include "specimens/quasi_static.hpp"

#include "models/homogeneous.hpp"
#include "models/viscoelastic_point.hpp"
#include "models/rubber_law.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <utility>
#include <variant>

namespace calib::specimens {

const char* to_string(QuasiStaticLoss l) {
  switch (l) {
    case QuasiStaticLoss::none: return "none";
    case QuasiStaticLoss::kinetic_energy: return "kinetic_energy";
    case QuasiStaticLoss::load_drop: return "load_drop";
    case QuasiStaticLoss::newton_failure: return "newton_failure";
    case QuasiStaticLoss::tangent_indefinite: return "tangent_indefinite";
    case QuasiStaticLoss::left_homogeneous_path: return "left_homogeneous_path";
  }
  return "?";
}

void QuasiStaticVerdict::lose(QuasiStaticLoss why, double strain, std::string what) {
  if (!quasi_static && lost_at_strain <= strain) return;
  quasi_static = false;
  reason = why;
  lost_at_strain = strain;
  detail = std::move(what);
}

QuasiStaticVerdict judge_quasi_static(const std::vector<double>& strain,
                                      const std::vector<double>& stress,
                                      const std::vector<double>& ke_ie, double max_strain,
                                      const QuasiStaticLimits& limits) {
  QuasiStaticVerdict v;
  const auto pct = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return std::string(b);
  };
  for (std::size_t i = 0; i < strain.size() && i < ke_ie.size(); ++i)
    if (ke_ie[i] > limits.kinetic_internal) {
      v.lose(QuasiStaticLoss::kinetic_energy, strain[i],
             "kinetic / internal energy " + pct(ke_ie[i]) + " > " + pct(limits.kinetic_internal));
      break;
    }
  double peak = 0.0;
  const std::size_t n = std::min(strain.size(), stress.size());
  // A fall that the next load_drop_points points do not climb back out of (above the peak
  // before it): contact chatter of the frictional prism, a bin that catches side nodes folding
  // onto a platen, dips by ~1 % and is back above the peak at the next point.
  const auto sustained = [&](std::size_t i, double pk) {
    for (std::size_t j = i + 1; j < n && j <= i + static_cast<std::size_t>(limits.load_drop_points);
         ++j)
      if (stress[j] >= pk) return false;
    return true;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const bool rising = i > 0 && strain[i] > strain[i - 1];
    if (rising && strain[i] >= limits.load_drop_from * max_strain &&
        stress[i] < (1.0 - limits.load_drop) * peak && sustained(i, peak)) {
      v.lose(QuasiStaticLoss::load_drop, strain[i],
             "nominal stress " + pct(stress[i]) + " MPa fell " +
                 pct(100.0 * (1.0 - stress[i] / peak)) + " % below its peak " + pct(peak) +
                 " MPa (limit " + pct(100.0 * limits.load_drop) + " %)");
      break;
    }
    peak = std::max(peak, stress[i]);
  }
  return v;
}

// The fundamental state of a rubber-only block or cylinder between frictionless walls is the
// homogeneous uniaxial compression of its law (models/homogeneous.hpp): a run whose nominal
// stress leaves it has bifurcated (docs/prism-bifurcation.md). Judged from the same start as the
// load drop; a law without a homogeneous state there (a MAT_027 volumetric term that is not
// convex, homogeneous.hpp) is not judged.
void judge_homogeneous_path(const models::MaterialSet& m, double max_strain,
                            const std::vector<double>& strain, const std::vector<double>& stress,
                            QuasiStaticVerdict& verdict, const std::vector<double>& prony_time) {
  const QuasiStaticLimits lim;
  const models::RubberLaw law = models::rubber_law(m);
  const bool visco = m.prony_terms > 0;
  if (visco && prony_time.size() != strain.size()) return;  // no clock: not judged
  auto closed = [&](double e) {
    return std::visit(
        [&](const auto& l) {
          return -models::homogeneous_compressible(models::Mode::uniaxial, l, 1.0 - e).P;
        },
        law);
  };
  try {
    std::vector<double> path;  // the viscoelastic point over the whole history
    if (visco) {
      std::vector<double> lambda;
      for (double e : strain) lambda.push_back(1.0 - e);
      path = std::visit(
          [&](const auto& l) {
            return models::viscoelastic_compressible(models::Mode::uniaxial, l,
                                                     models::prony_series(m), prony_time, lambda, 4)
                .P;
          },
          law);
    }
    for (std::size_t i = 0; i < strain.size(); ++i) {
      if (strain[i] < lim.load_drop_from * max_strain || !(strain[i] < 1.0)) continue;
      const double ref = visco ? -path[i] : closed(strain[i]);
      const double d = stress[i] / ref - 1.0;
      if (std::abs(d) > lim.homogeneous_path) {
        char what[200];
        std::snprintf(what, sizeof what,
                      "nominal stress %.4g MPa is %+.1f %% off the homogeneous closed form %.4g "
                      "MPa (limit %.0f %%)",
                      stress[i], 100 * d, ref, 100 * lim.homogeneous_path);
        verdict.lose(QuasiStaticLoss::left_homogeneous_path, strain[i], what);
        return;
      }
    }
  } catch (const std::exception&) {}
}

}  // namespace calib::specimens
