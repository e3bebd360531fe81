#include "specimens/homogeneous_block.hpp"

#include "calib/fe/model.hpp"
#include "models/prony.hpp"
#include "models/rubber_law.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace calib::specimens {

double BlockResult::stress_at(double lambda) const {
  if (stretch.empty()) throw std::logic_error("BlockResult::stress_at: empty curve");
  if (lambda <= stretch.front()) return stress.front();
  if (lambda >= stretch.back()) return stress.back();
  const auto it = std::upper_bound(stretch.begin(), stretch.end(), lambda);
  const std::size_t i = static_cast<std::size_t>(it - stretch.begin());
  const double t = (lambda - stretch[i - 1]) / (stretch[i] - stretch[i - 1]);
  return stress[i - 1] + t * (stress[i] - stress[i - 1]);
}

BlockResult simulate_homogeneous_block(const models::MaterialSet& m, const BlockSetup& s) {
  using namespace calib::fe;
  if (!(s.stretch_end > 0.0) || std::abs(s.stretch_end - 1.0) < 1e-6)
    throw std::invalid_argument("homogeneous block: stretch_end must be > 0 and != 1");
  if (s.cells < 1 || !(s.length > 0.0) || !(s.transits >= 5.0) ||
      !(s.ramp_fraction > 0.0 && s.ramp_fraction < 1.0) || s.output_points < 2)
    throw std::invalid_argument(
        "homogeneous block: need cells >= 1, length > 0, transits >= 5, 0 < ramp_fraction < 1, "
        "output_points >= 2");
  const auto t0 = std::chrono::steady_clock::now();
  const double L = s.length;
  Model model;
  auto blk = add_block(model.nodes(),
                       {.nx = s.cells, .ny = s.cells, .nz = s.cells, .lx = L, .ly = L, .lz = L});
  if (const auto why = models::prony_error(m))
    throw std::invalid_argument("homogeneous block: " + *why);
  HexSet& block = model.add_hexes("block", blk.hexes, models::rubber_law(m), m.rho0);
  if (m.prony_terms > 0) block.set_prony(models::prony_series(m));
  model.bc().fix(blk.face(Face::xmin), kDofX);
  model.bc().fix(blk.face(Face::ymin), kDofY);
  model.bc().fix(blk.face(Face::zmin), kDofZ);

  // Run time from the shear wave (the slow wave sets how fast the lateral faces follow).
  const double G = std::max(models::rubber_shear_modulus(m), 1e-6);
  const double transit = L / std::sqrt(G / m.rho0);
  const double t_run = s.transits * transit;
  const double t_ramp = s.ramp_fraction * t_run;
  // Displacement of smooth_ramp(v, t_ramp) at t >= t_ramp is v (t - t_ramp / 2).
  const double u_end = (s.stretch_end - 1.0) * L;
  const double v = u_end / (t_run - 0.5 * t_ramp);
  const NodeSet xmax = blk.face(Face::xmax);
  model.bc().prescribe_velocity(xmax, 0, smooth_ramp(v, t_ramp));
  if (s.mode == models::Mode::equibiaxial)
    model.bc().prescribe_velocity(blk.face(Face::ymax), 1, smooth_ramp(v, t_ramp));
  if (s.mode == models::Mode::planar) model.bc().fix(blk.face(Face::ymax), kDofY);

  const NodeSet xmin = blk.face(Face::xmin);
  const Index probe = blk.node(s.cells, 0, 0);
  const double area = L * L;
  BlockResult r;
  const auto stats = model.run(t_run, Output::every_time(t_run / s.output_points), [&](Model& mm) {
    if (mm.steps() == 0) return;
    const double lam = mm.position_at_output(probe, 0) / L;
    r.stretch.push_back(lam);
    r.stress.push_back(-mm.reaction(xmin)[0] / area);
    r.time.push_back(mm.output_time());
    const auto& e = mm.energies();
    if (mm.output_time() > t_ramp && e.internal > 0.0)
      r.kinetic_internal_max = std::max(r.kinetic_internal_max, e.kinetic / e.internal);
  });
  // Reference state first, then sort by stretch (compression runs record decreasing stretch).
  r.stretch.push_back(1.0);
  r.stress.push_back(0.0);
  r.time.push_back(0.0);
  std::vector<std::size_t> idx(r.stretch.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::sort(idx.begin(), idx.end(),
            [&](std::size_t a, std::size_t b) { return r.stretch[a] < r.stretch[b]; });
  BlockResult out;
  for (std::size_t i : idx) {
    if (!out.stretch.empty() && !(r.stretch[i] > out.stretch.back()))
      continue;  // strictly increasing
    out.stretch.push_back(r.stretch[i]);
    out.stress.push_back(r.stress[i]);
    out.time.push_back(r.time[i]);
  }
  out.steps = stats.steps;
  out.kinetic_internal_max = r.kinetic_internal_max;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace calib::specimens
