// Where and how the largest contact penetration of the [KM07] section 8 full-scale case arises
// (docs/validation-plate-impact.md, "Full-scale case"): runs PlateImpactSetup::full_scale() (cord
// area 3 x 28.572 / 9.365, as the [validation] test) to t_end, records every slave's penetration
// every cycle, and prints the worst slave, its penetration over the 40 cycles before and 20 after
// its maximum (a one-cycle jump = a search miss; a build-up over cycles = the penalty response) and
// how many slave-cycles exceed 0.3 mm.
//   trace_penetration [depth|width = ImpactPlane, default depth] [t_end_ms = 0.15]
#include "validation/plate_impact.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace calib;
int main(int argc, char** argv) {
  specimens::PlateImpactSetup s = specimens::PlateImpactSetup::full_scale();
  if (argc > 1 && std::string(argv[1]) == "width") s.plane = specimens::ImpactPlane::width;
  s.t_end = argc > 2 ? std::atof(argv[2]) : 0.15;
  models::MaterialSet m;
  m.cord_area = 3.0 * 28.572 / 9.365;
  auto b = specimens::build_plate_impact(m, s);
  const auto& n = b.model.nodes();
  const std::size_t ns = b.slaves.size();
  std::vector<std::vector<float>> pen;
  std::vector<double> ts;
  b.model.run(s.t_end, fe::Output::every_steps(1), [&](fe::Model& md) {
    std::vector<float> p(ns);
    for (std::size_t k = 0; k < ns; ++k) p[k] = static_cast<float>(b.contact->penetration(k));
    pen.push_back(std::move(p));
    ts.push_back(md.output_time());
  });
  std::size_t ks = 0, ss = 0;
  float best = 0;
  for (std::size_t st = 0; st < pen.size(); ++st)
    for (std::size_t k = 0; k < ns; ++k)
      if (pen[st][k] > best) best = pen[st][k], ks = k, ss = st;
  const fe::Index node = b.slaves[ks];
  std::printf(
      "max pen %.4f mm at step %zu t %.5f ms, slave %zu node %d at t = 0 (%.2f %.2f %.2f) mass "
      "%.4f g; ratio %.4f\n",
      best, ss, ts[ss], ks, (int)node, n.X[0][node], n.X[1][node], n.X[2][node], n.m[node],
      b.contact->max_penetration_ratio());
  for (std::size_t st = ss > 40 ? ss - 40 : 0; st < std::min(pen.size(), ss + 20); ++st) {
    int act = 0;
    float mx = 0;
    for (std::size_t k = 0; k < ns; ++k) {
      if (pen[st][k] > 0) ++act;
      mx = std::max(mx, pen[st][k]);
    }
    std::printf("step %zu t %.5f pen(k*) %.4f  max %.4f  active %d\n", st, ts[st], pen[st][ks], mx,
                act);
  }
  // How many slave-steps exceed 0.3 mm, and in how many distinct slaves.
  int cnt = 0;
  std::vector<int> hit(ns, 0);
  for (auto& p : pen)
    for (std::size_t k = 0; k < ns; ++k)
      if (p[k] > 0.3f) ++cnt, hit[k] = 1;
  int nh = 0;
  for (int h : hit) nh += h;
  std::printf("slave-steps with pen > 0.3 mm: %d over %d slaves\n", cnt, nh);
  return 0;
}
