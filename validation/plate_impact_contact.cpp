// Contact intervals and phases of the plate impact (see plate_impact_contact.hpp).
#include "validation/plate_impact_contact.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace calib::specimens {

Intervals merge_contact_intervals(const Intervals& in) {
  Intervals merged, out;
  for (const auto& iv : in) {
    if (!merged.empty() && iv.first - merged.back().second < 0.02)
      merged.back().second = iv.second;
    else
      merged.push_back(iv);
  }
  for (const auto& iv : merged)
    if (iv.second - iv.first >= 0.02) out.push_back(iv);
  return out;
}

Intervals force_intervals(const std::vector<std::pair<double, double>>& force_trace, double& peak) {
  std::vector<std::pair<double, double>> mean;  // (window start, mean force)
  std::size_t k0 = 0;
  while (k0 < force_trace.size()) {
    std::size_t k1 = k0;
    double acc = 0.0;
    while (k1 < force_trace.size() && force_trace[k1].first < force_trace[k0].first + 0.02)
      acc += force_trace[k1++].second;
    mean.emplace_back(force_trace[k0].first, acc / static_cast<double>(k1 - k0));
    k0 = k1;
  }
  for (const auto& [t, f] : mean) peak = std::max(peak, f);
  Intervals fraw;
  bool on = false;
  double ton = 0.0;
  for (std::size_t k = 0; k < mean.size(); ++k) {
    const bool now = mean[k].second > 0.1 * peak;
    if (now && !on) on = true, ton = mean[k].first;
    if (!now && on) on = false, fraw.emplace_back(ton, mean[k].first);
  }
  if (on) fraw.emplace_back(ton, force_trace.back().first);
  return merge_contact_intervals(fraw);
}

namespace {

// The friction state of one phase [a, e] (ContactPhase's friction fields).
void friction_over_phase(ContactPhase& ph, const std::vector<FrictionSample>& fric_trace) {
  const double a = ph.start, e = ph.end;
  std::array<double, 3> In{0, 0, 0}, It{0, 0, 0};
  double i_stick = 0, i_all = 0, e0 = -1, e1 = 0, ws0 = 0, wa0 = 0, ws1 = 0, wa1 = 0;
  for (std::size_t k = 1; k < fric_trace.size(); ++k) {
    const auto &p = fric_trace[k - 1], &q = fric_trace[k];
    if (q.t < a || q.t > e) continue;
    const double dt = q.t - p.t;
    for (int d = 0; d < 3; ++d)
      In[d] += 0.5 * (p.fn[d] + q.fn[d]) * dt, It[d] += 0.5 * (p.ft[d] + q.ft[d]) * dt;
    i_stick += 0.5 * (p.stick + q.stick) * dt, i_all += 0.5 * (p.all + q.all) * dt;
    if (e0 < 0) e0 = p.e_fric;
    e1 = q.e_fric;
    if (q.t <= a + 0.02) ws0 += q.slip_w, wa0 += q.all;
    if (q.t >= e - 0.02) ws1 += q.slip_w, wa1 += q.all;
  }
  ph.normal_impulse = std::hypot(In[0], In[1], In[2]);
  ph.tangential_impulse = std::hypot(It[0], It[1], It[2]);
  ph.friction_work = e0 < 0 ? 0.0 : e1 - e0;
  ph.stick_share = i_all > 0 ? i_stick / i_all : 0.0;
  ph.slip_speed_start = wa0 > 0 ? ws0 / wa0 : 0.0;
  ph.slip_speed_end = wa1 > 0 ? ws1 / wa1 : 0.0;
}

}  // namespace

std::vector<ContactPhase> contact_phases(const Intervals& force_intervals,
                                         const std::vector<WhereSample>& where_trace,
                                         const std::vector<FrictionSample>& friction_trace) {
  std::vector<ContactPhase> phases;
  for (const auto& [a, e] : force_intervals) {
    ContactPhase ph;
    ph.start = a, ph.end = e;
    double w = 0;
    for (const auto& q : where_trace)
      if (q[0] >= a && q[0] <= e) ph.centre[0] += q[1], ph.centre[1] += q[2], w += q[3];
    if (w > 0) ph.centre[0] /= w, ph.centre[1] /= w;
    friction_over_phase(ph, friction_trace);
    phases.push_back(ph);
  }
  return phases;
}

}  // namespace calib::specimens
