// Stability of the homogeneous compression path of the compression prism (22.16 x 22.16 x 18 mm)
// or the rubber-only cylinder (25 x 18 mm, O-grid) between frictionless platens: the table of
// docs/prism-bifurcation.md (strain, lowest omega^2 of the free tangent, negative count), the
// critical strain by bisection on the inertia, the mode shape there (VTU) and its symmetry; and,
// with `explicit`, the deviation of an explicit specimens::simulate-equivalent run (frictionless,
// Setup::fast or paper) from the homogeneous state, projected on the tangent's lowest modes.
//
//   prism_bifurcation [prism|cylinder] [refine] [max_strain] [step] [vtu_dir]
//   prism_bifurcation explicit [fast|paper] [vtu_dir]
//   prism_bifurcation lattice       (bulk element stability, bifurcation_util.hpp
//   lattice_stability) prism_bifurcation static [prism|cylinder] [max_strain]   (static path,
//   frictionless, vs closed form)
// Defaults: prism 1 0.75 0.05 (no VTU). C10 0.8, C01 3.1 MPa, nu 0.495 (split form).
#include "bifurcation_util.hpp"

#include "calib/fe/vtu.hpp"
#include "specimens/meshes.hpp"
#include "specimens/specimen.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <tuple>

using namespace calib;
using namespace calib::fe;
using calib::fe::test::HomogeneousCompression;

namespace {

struct Mesh {
  Model model;
  NodeSet bottom, top;
  double H = 18.0, area0 = 0.0;
  std::vector<Index> conn;
};

void make_mesh(Mesh& m, bool cylinder, int r) {
  HexConnectivity hexes;
  if (cylinder) {
    const auto cyl = specimens::add_cylinder(m.model.nodes(), 12.5, 18.0, 8 * r, 3 * r, 11 * r);
    hexes = cyl.hexes;
    m.area0 = std::numbers::pi * 12.5 * 12.5;
  } else {
    const double side = 12.5 * std::sqrt(std::numbers::pi);
    const Block blk =
        add_block(m.model.nodes(),
                  {.nx = 9 * r, .ny = 9 * r, .nz = 11 * r, .lx = side, .ly = side, .lz = 18.0});
    hexes = blk.hexes;
    m.area0 = side * side;
  }
  for (const auto& h : hexes) m.conn.insert(m.conn.end(), h.begin(), h.end());
  m.model.add_hexes("rubber", hexes, test::bifurcation_law(), 1.02e-3);
  const auto& X = m.model.nodes().X;
  for (std::size_t i = 0; i < m.model.nodes().size(); ++i) {
    if (std::abs(X[2][i]) < 1e-9) m.bottom.push_back(static_cast<Index>(i));
    if (std::abs(X[2][i] - m.H) < 1e-9) m.top.push_back(static_cast<Index>(i));
  }
}

// Symmetry of a node field d (3 per node, system order) under the mirrors of the mesh about its
// centre: c = sum d . (R d o R^-1) / sum |d|^2, +1 even, -1 odd, between: mixed.
struct Parity {
  double x = 0, y = 0, z = 0, diag = 0;
};
Parity parity(const StaticSystem& sys, const Eigen::VectorXd& d, double H) {
  const auto& X = sys.x0();
  double cx = 0, cy = 0;
  const long nn = sys.size() / 3;
  for (long a = 0; a < nn; ++a)
    cx += X[0][sys.node_of_dof(3 * a)], cy += X[1][sys.node_of_dof(3 * a)];
  cx /= nn, cy /= nn;
  auto key = [](double x, double y, double z) {
    return std::tuple<long, long, long>(std::lround(x * 1e5), std::lround(y * 1e5),
                                        std::lround(z * 1e5));
  };
  std::map<std::tuple<long, long, long>, long> at;
  for (long a = 0; a < nn; ++a) {
    const Index i = sys.node_of_dof(3 * a);
    at[key(X[0][i], X[1][i], X[2][i])] = a;
  }
  const double norm = d.squaredNorm();
  auto corr = [&](int mode) {
    double s = 0;
    for (long a = 0; a < nn; ++a) {
      const Index i = sys.node_of_dof(3 * a);
      double x = X[0][i], y = X[1][i], z = X[2][i];
      std::array<double, 3> sgn{1, 1, 1};
      int px = 0, py = 1;
      if (mode == 0) x = 2 * cx - x, sgn[0] = -1;
      if (mode == 1) y = 2 * cy - y, sgn[1] = -1;
      if (mode == 2) z = H - z, sgn[2] = -1;
      if (mode == 3) std::tie(x, y) = std::pair{cx + (y - cy), cy + (x - cx)}, px = 1, py = 0;
      const auto it = at.find(key(x, y, z));
      if (it == at.end()) return std::numeric_limits<double>::quiet_NaN();
      const long b = it->second;
      // (R d)(R p) = R d(p): components permuted / flipped.
      s += d[3 * a + 0] * sgn[0] * d[3 * b + px] + d[3 * a + 1] * sgn[1] * d[3 * b + py] +
           d[3 * a + 2] * sgn[2] * d[3 * b + 2];
    }
    return s / norm;
  };
  return {corr(0), corr(1), corr(2), corr(3)};
}

// Sway: mean x and y displacement of the top face minus the bottom face over the largest nodal
// |d| (a tilt / Euler sway of a block between frictionless platens has it O(1)).
double sway(const StaticSystem& sys, const Eigen::VectorXd& d, const Mesh& m) {
  auto mean = [&](const NodeSet& s, int c) {
    double v = 0;
    for (Index i : s) v += d[sys.dof(i, c)];
    return v / static_cast<double>(s.size());
  };
  double big = 0;
  for (long k = 0; k < d.size(); ++k) big = std::max(big, std::abs(d[k]));
  return std::hypot(mean(m.top, 0) - mean(m.bottom, 0), mean(m.top, 1) - mean(m.bottom, 1)) / big;
}

// Share of the mode's squared norm that is not affine element by element: for each hex the
// least-squares affine field a + B X through its 8 nodal vectors is removed. ~0 for a smooth
// (long-wave) mode, ~1 for an element-scale (hourglass / checkerboard) one.
double non_affine_share(const StaticSystem& sys, const Eigen::VectorXd& d, const Mesh& m) {
  const auto& X = sys.x0();
  double res = 0, tot = 0;
  for (std::size_t e = 0; e < m.conn.size() / 8; ++e) {
    Eigen::Matrix<double, 8, 4> A;
    Eigen::Matrix<double, 8, 3> D;
    for (int a = 0; a < 8; ++a) {
      const Index i = m.conn[8 * e + a];
      A.row(a) << 1.0, X[0][i], X[1][i], X[2][i];
      for (int c = 0; c < 3; ++c) D(a, c) = d[sys.dof(i, c)];
    }
    const Eigen::Matrix<double, 4, 3> C = A.colPivHouseholderQr().solve(D);
    res += (D - A * C).squaredNorm();
    tot += D.squaredNorm();
  }
  return tot > 0 ? res / tot : 0.0;
}

// Shares of the mode's squared norm on the lateral surface nodes and on the vertical edges (nodes
// on two lateral faces of the box; none on the cylinder), against their shares of the nodes.
std::pair<double, double> surface_edge_share(const StaticSystem& sys, const Eigen::VectorXd& d) {
  const auto& X = sys.x0();
  const long nn = sys.size() / 3;
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, rmax = 0, cx = 0, cy = 0;
  for (long a = 0; a < nn; ++a) {
    const Index i = sys.node_of_dof(3 * a);
    for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], X[c][i]), hi[c] = std::max(hi[c], X[c][i]);
  }
  cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]);
  for (long a = 0; a < nn; ++a) {
    const Index i = sys.node_of_dof(3 * a);
    rmax = std::max(rmax, std::hypot(X[0][i] - cx, X[1][i] - cy));
  }
  const double tol = 1e-6;
  double surf = 0, edge = 0, tot = 0;
  for (long a = 0; a < nn; ++a) {
    const Index i = sys.node_of_dof(3 * a);
    const double n2 = d.segment<3>(3 * a).squaredNorm();
    int faces = 0;
    for (int c = 0; c < 2; ++c)
      faces += (std::abs(X[c][i] - lo[c]) < tol) + (std::abs(X[c][i] - hi[c]) < tol);
    const bool on_circle = std::abs(std::hypot(X[0][i] - cx, X[1][i] - cy) - rmax) < 1e-6 * rmax;
    if (faces > 0 || on_circle) surf += n2;
    if (faces > 1) edge += n2;
    tot += n2;
  }
  return {surf / tot, edge / tot};
}

void write_mode(const std::filesystem::path& file, Mesh& m, StaticSystem& sys,
                const Eigen::VectorXd& u,
                const std::vector<std::pair<std::string, Eigen::VectorXd>>& fields) {
  Eigen::VectorXd g;
  sys.net_force(u, g);  // places the model at u
  VtuFrame f(m.model.nodes());
  f.add_hexes(m.conn);
  for (const auto& [name, d] : fields) {
    auto& pf = f.point_field(name, 3);
    pf.values.assign(3 * m.model.nodes().size(), 0.0);
    double big = 0;
    for (long k = 0; k < d.size(); ++k) big = std::max(big, std::abs(d[k]));
    for (long k = 0; k < d.size(); ++k)
      pf.values[3 * sys.node_of_dof(k) + k % 3] = d[k] / (big > 0 ? big : 1.0);
  }
  write_vtu(file, f);
  std::printf("  wrote %s\n", file.c_str());
}

int table(bool cylinder, int r, double emax, double de, const char* vtu) {
  const auto t0 = std::chrono::steady_clock::now();
  Mesh m;
  make_mesh(m, cylinder, r);
  HomogeneousCompression hc(m.model, m.bottom, m.top, m.H, test::bifurcation_law());
  StaticSystem& sys = hc.system();
  std::printf("%s, refine %d: %zu nodes, %ld DOFs\n",
              cylinder ? "compression_cylinder" : "compression_prism", r, m.model.nodes().size(),
              sys.size());
  std::printf("%7s %9s %9s %9s %10s %12s %12s %12s %12s %4s\n", "strain", "P_closed", "P_mesh",
              "l2", "eq.resid", "omega2_1", "omega2_2", "omega2_3", "omega2_4", "neg");
  double last_ok = -1, first_bad = -1;
  for (int k = 0; k * de <= emax + 1e-12; ++k) {
    const double e = k * de;
    const auto cf = hc.closed_form(e);
    const double Pm = hc.reaction_stress(e, m.top, m.area0);
    const double res = hc.equilibrium_residual(e);
    const auto st = hc.stability(e, 4);
    std::printf("%7.3f %9.4f %9.4f %9.5f %10.1e %12.5e %12.5e %12.5e %12.5e %4ld%s\n", e, -cf.P, Pm,
                cf.l2, res, st.omega2[0], st.omega2[1], st.omega2[2], st.omega2[3],
                st.inertia.negative, st.converged ? "" : " (not converged)");
    std::fflush(stdout);
    if (st.inertia.negative == 0)
      last_ok = e;
    else if (first_bad < 0)
      first_bad = e;
  }
  if (first_bad < 0) {
    std::printf("no negative eigenvalue up to %.3f\n", emax);
    return 0;
  }
  const double ecr = hc.critical_strain(last_ok, first_bad, 1e-4);
  std::printf("critical strain (first negative eigenvalue): %.4f  (stretch %.4f)\n", ecr, 1 - ecr);
  for (double e : {ecr + 2e-4, ecr + 0.05}) {
    if (e > emax + 0.05) break;
    const auto st = hc.stability(e, 4);
    std::printf("modes at strain %.4f (negatives %ld):\n", e, st.inertia.negative);
    std::vector<std::pair<std::string, Eigen::VectorXd>> fields;
    for (int j = 0; j < 4; ++j) {
      const Parity p = parity(sys, st.modes[j], m.H);
      std::printf(
          "  omega2 %.4e: parity mirror-x %+.3f mirror-y %+.3f mirror-z(mid-height) %+.3f diagonal "
          "%+.3f; sway %.3f;"
          " non-affine share %.3f; on lateral surface %.3f, on vertical edges %.3f\n",
          st.omega2[j], p.x, p.y, p.z, p.diag, sway(sys, st.modes[j], m),
          non_affine_share(sys, st.modes[j], m), surface_edge_share(sys, st.modes[j]).first,
          surface_edge_share(sys, st.modes[j]).second);
      fields.emplace_back("mode" + std::to_string(j + 1), st.modes[j]);
    }
    if (vtu) {
      std::filesystem::create_directories(vtu);
      char name[96];
      std::snprintf(name, sizeof name, "%s_r%d_modes_at_%.4f.vtu", cylinder ? "cylinder" : "prism",
                    r, e);
      write_mode(std::filesystem::path(vtu) / name, m, sys, hc.displacement(e), fields);
    }
  }
  std::printf("wall %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}

// Explicit frictionless run of the specimen (the same mesh numbering as make_mesh(prism, 1)):
// at each output strain, the deviation d = x - x_hom (rigid in-plane translation removed) and
// its mass-weighted projection on the lowest tangent modes of the homogeneous state there.
int explicit_run(bool paper, const char* vtu) {
  models::MaterialSet mat;
  mat.A1 = 0.8, mat.A2 = 3.1, mat.nu = 0.495, mat.form = models::RubberForm::split;
  auto s = paper ? specimens::Setup::paper(specimens::Test::compression_prism)
                 : specimens::Setup::fast(specimens::Test::compression_prism);
  s.cords = specimens::CordPlacement::none, s.cord_layers = 0, s.friction = 0.0,
  s.max_strain = 0.70;
  specimens::Built b = specimens::build(mat, s);
  Mesh m;
  make_mesh(m, false, 1);
  HomogeneousCompression hc(m.model, m.bottom, m.top, m.H, test::bifurcation_law());
  StaticSystem& sys = hc.system();
  if (b.model.nodes().size() != m.model.nodes().size()) {
    std::fprintf(stderr, "node count differs (%zu vs %zu)\n", b.model.nodes().size(),
                 m.model.nodes().size());
    return 1;
  }
  b.model.initialize();
  std::printf("explicit %s (speed %.2f m/s, ramp %.3f ms, t_end %.3f ms), frictionless\n",
              paper ? "paper" : "fast", s.speed, b.ramp_time, b.t_end);
  std::printf("%7s %9s %9s %10s %8s %8s %8s %8s %8s %8s %8s %8s\n", "strain", "P_expl", "P_closed",
              "|d|max mm", "KE/IE", "par-x", "par-y", "par-z", "proj1", "proj1+2", "sway",
              "nonaff");
  const auto& mass = b.model.nodes().m;
  std::optional<PvdSeries> series;
  if (vtu)
    std::filesystem::create_directories(vtu), series.emplace(vtu, "prism_explicit_frictionless");
  std::vector<double> report = {0.30, 0.40, 0.45, 0.50, 0.55, 0.60, 0.65, 0.70};
  std::size_t next = 0;
  b.model.run(b.t_end, Output::every_steps(1), [&](Model& mod) {
    if (next >= report.size()) return;
    const double disp = b.top_wall->displacement();
    const double e = disp / m.H;
    if (e < report[next]) return;
    ++next;
    const Eigen::VectorXd uh = hc.displacement(e);
    const auto& nx = mod.nodes().x;
    const auto& X0 = sys.x0();
    Eigen::VectorXd d(sys.size());
    for (long k = 0; k < sys.size(); ++k) {
      const Index i = sys.node_of_dof(k);
      d[k] = nx[k % 3][i] - X0[k % 3][i] - uh[k];
    }
    // Remove the mean in-plane translation (frictionless platens: the body may drift).
    for (int c = 0; c < 2; ++c) {
      double mean = 0, msum = 0;
      for (long k = c; k < d.size(); k += 3)
        mean += mass[sys.node_of_dof(k)] * d[k], msum += mass[sys.node_of_dof(k)];
      mean /= msum;
      for (long k = c; k < d.size(); k += 3) d[k] -= mean;
    }
    const auto st = hc.stability(e, 4);
    // Mass-weighted projection of d on modes 1 and 1-2 (modes are M-orthonormal on free DOFs).
    double dn = 0, p1 = 0, p12 = 0;
    Eigen::VectorXd dm = d;
    for (long k = 0; k < d.size(); ++k) dm[k] *= mass[sys.node_of_dof(k)];
    dn = std::sqrt(d.dot(dm));
    const double c1 = st.modes[0].dot(dm), c2 = st.modes[1].dot(dm);
    p1 = std::abs(c1) / dn, p12 = std::hypot(c1, c2) / dn;
    const Parity p = parity(sys, d, m.H);
    const double ie = mod.energies().internal, ke = mod.energies().kinetic;
    std::printf("%7.3f %9.4f %9.4f %10.3e %8.4f %+8.3f %+8.3f %+8.3f %8.3f %8.3f %8.3f %8.3f\n", e,
                b.top_wall->force() / b.area0, -hc.closed_form(e).P, d.lpNorm<Eigen::Infinity>(),
                ie > 0 ? ke / ie : 0.0, p.x, p.y, p.z, p1, p12, sway(sys, d, m),
                non_affine_share(sys, d, m));
    std::fflush(stdout);
    if (series) {
      VtuFrame f(mod.nodes());
      f.add_hexes(m.conn);
      auto& pf = f.point_field("deviation", 3);
      pf.values.assign(3 * mod.nodes().size(), 0.0);
      for (long k = 0; k < d.size(); ++k) pf.values[3 * sys.node_of_dof(k) + k % 3] = d[k];
      auto& mf = f.point_field("mode1", 3);
      mf.values.assign(3 * mod.nodes().size(), 0.0);
      for (long k = 0; k < d.size(); ++k)
        mf.values[3 * sys.node_of_dof(k) + k % 3] = st.modes[0][k];
      series->add(e, f);
    }
  });
  return 0;
}

int lattice() {
  const double side = 12.5 * std::sqrt(std::numbers::pi);
  const double hx = side / 9, hz = 18.0 / 11;
  const auto law = test::bifurcation_law();
  std::printf("periodic lattice of %.4f x %.4f x %.4f mm hexes (the prism's element)\n", hx, hx,
              hz);
  std::printf("%7s %14s %22s\n", "strain", "min eig K(k)", "k h / pi at the min");
  for (int k = 0; k <= 15; ++k) {
    const double e = 0.05 * k;
    const auto ls = test::lattice_stability(law, hx, hx, hz, e, 8);
    std::printf("%7.3f %14.5e   (%.3f, %.3f, %.3f)\n", e, ls.min_eigenvalue,
                ls.kh[0] / std::numbers::pi, ls.kh[1] / std::numbers::pi,
                ls.kh[2] / std::numbers::pi);
  }
  for (int n : {4, 8, 16}) {
    const double ec = test::lattice_critical_strain(law, hx, hx, hz, 0.0, 0.75, 1e-5, n);
    if (std::isnan(ec)) {
      std::printf("grid %d^3: no lattice instability up to 75 %% strain\n", n);
      continue;
    }
    const auto ls = test::lattice_stability(law, hx, hx, hz, ec + 1e-4, n);
    std::printf("critical strain (grid %d^3): %.5f, wave k h / pi = (%.3f, %.3f, %.3f)\n", n, ec,
                ls.kh[0] / std::numbers::pi, ls.kh[1] / std::numbers::pi,
                ls.kh[2] / std::numbers::pi);
  }
  // Cubic elements of the same law: the aspect ratio's share.
  std::printf("cube elements: min eig at 75 %% strain %.4e\n",
              test::lattice_stability(law, 1.0, 1.0, 1.0, 0.75, 16).min_eigenvalue);
  return 0;
}

int static_path(bool cylinder, double max_strain) {
  models::MaterialSet mat;
  mat.A1 = 0.8, mat.A2 = 3.1, mat.nu = 0.495, mat.form = models::RubberForm::split;
  auto s = specimens::Setup::paper(cylinder ? specimens::Test::compression_cylinder
                                            : specimens::Test::compression_prism);
  s.cords = specimens::CordPlacement::none, s.cord_layers = 0, s.friction = 0.0,
  s.max_strain = max_strain;
  s.solver = specimens::Solver::static_equilibrium;
  s.output_points = static_cast<int>(std::lround(max_strain / 0.05)) + 1;  // every 5 %
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = specimens::simulate(mat, s);
  const auto law = test::bifurcation_law();
  std::printf("static path, %s, frictionless, %ld steps, %ld Newton, %ld cuts, %.1f s\n",
              specimens::to_string(s.test), r.stats.steps, r.stats.newton_iterations,
              r.stats.step_cuts,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  std::printf("%7s %11s %11s %10s\n", "strain", "P_static", "P_closed", "rel.err");
  const auto& e = r.curve.column("strain").values;
  const auto& P = r.curve.column("stress").values;
  for (std::size_t i = 1; i < e.size(); ++i) {
    const double Pc = -models::homogeneous_compressible(models::Mode::uniaxial, law, 1.0 - e[i]).P;
    std::printf("%7.4f %11.5f %11.5f %10.2e\n", e[i], P[i], Pc, P[i] / Pc - 1);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "prism";
  if (what == "explicit")
    return explicit_run(argc > 2 && std::string(argv[2]) == "paper", argc > 3 ? argv[3] : nullptr);
  if (what == "lattice") return lattice();
  if (what == "critical") {  // critical [prism|cylinder] refine lo hi: inertia bisection only
    const bool cyl = argc > 2 && std::string(argv[2]) == "cylinder";
    const int r = argc > 3 ? std::atoi(argv[3]) : 1;
    Mesh m;
    make_mesh(m, cyl, r);
    HomogeneousCompression hc(m.model, m.bottom, m.top, m.H, test::bifurcation_law());
    const auto t0 = std::chrono::steady_clock::now();
    const double lo = argc > 4 ? std::atof(argv[4]) : 0.3,
                 hi = argc > 5 ? std::atof(argv[5]) : 0.45;
    const double ec = hc.critical_strain(lo, hi, 1e-4);
    std::printf(
        "%s refine %d (%ld DOFs): critical strain %.4f in [%.3f, %.3f]; negatives at %.3f: %ld; "
        "%.1f s\n",
        cyl ? "cylinder" : "prism", r, hc.system().size(), ec, lo, hi, hi,
        hc.inertia(hi).value_or(Inertia{}).negative,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return 0;
  }
  if (what == "static")  // static [prism|cylinder] [max_strain]
    return static_path(argc > 2 && std::string(argv[2]) == "cylinder",
                       argc > 3 ? std::atof(argv[3]) : 0.70);
  const bool cylinder = what == "cylinder";
  if (!cylinder && what != "prism") {
    std::fprintf(
        stderr,
        "usage: prism_bifurcation [prism|cylinder] [refine] [max_strain] [step] [vtu_dir]\n"
        "       prism_bifurcation explicit [fast|paper] [vtu_dir]\n");
    return 2;
  }
  const int r = argc > 2 ? std::atoi(argv[2]) : 1;
  const double emax = argc > 3 ? std::atof(argv[3]) : 0.75;
  const double de = argc > 4 ? std::atof(argv[4]) : 0.05;
  return table(cylinder, r, emax, de, argc > 5 ? argv[5] : nullptr);
}
