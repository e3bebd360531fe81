// Sanity of the deck itself against closed forms: homogeneous uniaxial stress of one element and
// of a small block (symmetry planes on three faces, lateral faces free), solved by ccx, vs the
// compressible split Mooney-Rivlin response with the free lateral stretch solved by Newton
// (models/homogeneous.hpp, docs/theory.md 1.5 / 1.7). The nominal stress checks C10, C01 and
// the node order (a wrong order stops ccx with a negative Jacobian); the volume change
// J - 1 = lambda l2^2 - 1 checks D1 (the force barely depends on it at nu = 0.495: a factor 2
// in D1 moves P by < 0.1 % but J - 1 by ~50 %), here also at nu = 0.45 where J - 1 is larger.
// Every element type the cross-check may use must pass (homogeneous states are exact for all).
#include "calculix_harness.hpp"

#include "models/homogeneous.hpp"

#include <cstdio>
#include <optional>

using namespace calib;
namespace cx = calib::specimens::calculix;

namespace {

struct HomResult {
  double max_P_err = 0.0;  // max |P/P_law - 1|
  double max_J_err = 0.0;  // max |(J-1)/(J_law-1) - 1|
  double max_u_err = 0.0;  // max |u_probe - lambda_ramp| (displacement ramp check), mm
  int samples = 0;
  double wall = 0.0;
};

// The split Mooney-Rivlin law (C10 0.5, C01 4.2) or, with `yeoh`, that Yeoh law.
HomResult run_homogeneous(const std::filesystem::path& exe, int nx, int ny, int nz, double lam_end,
                          double nu, cx::Element element,
                          std::optional<models::Yeoh<double>> yeoh = std::nullopt) {
  const double L = 2.0, W = 2.0, H = 1.5;
  fe::Nodes nodes;
  const auto blk = fe::add_block(nodes, {.nx = nx, .ny = ny, .nz = nz, .lx = L, .ly = W, .lz = H});
  cx::Deck d;
  d.coordinates = cx::coordinates_of(nodes);
  d.hexes = blk.hexes;
  d.element = element;
  d.law = models::MooneyRivlinSplit<double>::from_nu(0.5, 4.2, nu);
  d.yeoh = yeoh;
  const fe::Index corner =
      blk.node(nx, ny, nz);  // on xmax, ymax, zmax: u = (u1, u2, u3) of the state
  d.node_sets = {{"XMIN", blk.face(fe::Face::xmin)},
                 {"YMIN", blk.face(fe::Face::ymin)},
                 {"ZMIN", blk.face(fe::Face::zmin)},
                 {"XMAX", blk.face(fe::Face::xmax)},
                 {"CORNER", {corner}}};
  d.fixed = {{"XMIN", 1, 1}, {"YMIN", 2, 2}, {"ZMIN", 3, 3}};
  d.prescribed = {{"XMAX", 1, (lam_end - 1.0) * L}};
  d.reaction_output = {"XMAX"};
  d.displacement_output = {"CORNER"};
  d.increments.initial = d.increments.maximum = 0.1;
  const cx::RunResult r = cx::run(d, {.ccx = exe, .threads = 1});
  const auto& rf = r.reactions("XMAX");
  const auto& uc = r.dat.displacements.at("CORNER").at(corner + 1);
  REQUIRE(uc.size() == rf.size());
  HomResult res;
  res.wall = r.wall_seconds;
  for (std::size_t i = 0; i < rf.size(); ++i) {
    REQUIRE(uc[i].time == rf[i].time);
    const double lam = 1.0 + uc[i].value[0] / L;
    // The prescribed value is ramped linearly in step time (CalculiX manual, "Loading").
    res.max_u_err =
        std::max(res.max_u_err, std::abs(uc[i].value[0] - rf[i].time * (lam_end - 1.0) * L));
    const double l2 = 1.0 + uc[i].value[1] / W, l3 = 1.0 + uc[i].value[2] / H;
    const auto st = yeoh ? models::homogeneous_compressible(models::Mode::uniaxial, *yeoh, lam)
                         : models::homogeneous_compressible(models::Mode::uniaxial, d.law, lam);
    const double P = rf[i].value[0] / (W * H);
    const double J = lam * l2 * l3, J_law = st.l1 * st.l2 * st.l3;
    res.max_P_err = std::max(res.max_P_err, std::abs(P / st.P - 1.0));
    res.max_J_err = std::max(res.max_J_err, std::abs((J - 1.0) / (J_law - 1.0) - 1.0));
    ++res.samples;
    if (std::getenv("CALIB_TEST_VERBOSE"))
      std::printf("  lam %.4f P %.6f P_law %.6f l2 %.6f l3 %.6f l_law %.6f J-1 %.4e J_law-1 %.4e\n",
                  lam, P, st.P, l2, l3, st.l2, J - 1.0, J_law - 1.0);
  }
  return res;
}

}  // namespace

TEST_CASE(
    "ccx: one element and a block in homogeneous uniaxial stress follow the split-MR closed form",
    "[calculix][homogeneous]") {
  const auto exe = test::ccx::ccx_or_skip();
  if (!exe) return;
  struct Case {
    int nx, ny, nz;
    double lam, nu;
    cx::Element el;
  };
  const Case cases[] = {
      {1, 1, 1, 2.0, 0.495, cx::Element::C3D8},  {1, 1, 1, 2.0, 0.495, cx::Element::C3D8I},
      {1, 1, 1, 2.0, 0.495, cx::Element::C3D8R}, {1, 1, 1, 0.5, 0.495, cx::Element::C3D8I},
      {1, 1, 1, 2.0, 0.45, cx::Element::C3D8I},  {4, 3, 2, 2.0, 0.495, cx::Element::C3D8I},
      {4, 3, 2, 0.5, 0.495, cx::Element::C3D8I}, {4, 3, 2, 2.0, 0.45, cx::Element::C3D8},
  };
  for (const Case& c : cases) {
    const HomResult r = run_homogeneous(*exe, c.nx, c.ny, c.nz, c.lam, c.nu, c.el);
    std::printf(
        "ccx homogeneous %s %dx%dx%d to %.1f nu %.3f: %d increments, max |P/P_law-1| %.2e, "
        "max |(J-1)/(J_law-1)-1| %.2e, ramp error %.1e mm, ccx %.2f s\n",
        std::string(cx::to_string(c.el)).c_str(), c.nx, c.ny, c.nz, c.lam, c.nu, r.samples,
        r.max_P_err, r.max_J_err, r.max_u_err, r.wall);
    CHECK(r.samples >= 10);
    CHECK(r.max_u_err < 1e-6);
    CHECK(r.max_P_err < 1e-4);  // measured 2e-6: the 7 digits ccx prints
    CHECK(r.max_J_err < 1e-3);  // measured 2e-5; a wrong D1 (e.g. K0 = 1/D1) gives ~0.5
  }
}

// The Yeoh law (models/yeoh.hpp) on ccx's *HYPERELASTIC, YEOH: the same homogeneous states against
// its compressible closed form, in tension to 2.0 and compression to 0.5, at constants whose
// C20 < 0 and C30 > 0 make all three terms matter: dW/dI1bar = C10 + 2 C20 x + 3 C30 x^2 with
// x = I1bar - 3, which is 2 at lambda 2 (the C20 and C30 terms -22 % and +13 % of C10) and 1.25
// at lambda 0.5 (-14 % and +5 %). A wrong order of C20 and C30 on the data line, or D1 read as a
// bulk modulus, moves P or J - 1 far beyond the bounds. At nu 0.45 the volume change is large
// enough to show the higher volumetric terms: with D2 = D3 = 0 on the line ccx 2.20 puts in terms
// of its own and J - 1 falls 26 % (P 1.9 %) below the closed form at lambda 2 (measured), hence
// io::kYeohNoHigherVolumetric. Measured with it: P within 2e-6, J - 1 within 2.3e-5.
TEST_CASE("ccx: a block in homogeneous uniaxial stress follows the Yeoh closed form",
          "[calculix][homogeneous][yeoh]") {
  const auto exe = test::ccx::ccx_or_skip();
  if (!exe) return;
  for (const double nu : {0.495, 0.45})
    for (const double lam : {2.0, 0.5}) {
      const auto yeoh = models::Yeoh<double>::from_nu(0.9, -0.05, 0.01, nu);
      const HomResult r = run_homogeneous(*exe, 2, 2, 2, lam, nu, cx::Element::C3D8I, yeoh);
      std::printf(
          "ccx homogeneous Yeoh 2x2x2 to %.1f nu %.3f: %d increments, max |P/P_law-1| %.2e, "
          "max |(J-1)/(J_law-1)-1| %.2e, ccx %.2f s\n",
          lam, nu, r.samples, r.max_P_err, r.max_J_err, r.wall);
      CHECK(r.samples >= 10);
      CHECK(r.max_u_err < 1e-6);
      CHECK(r.max_P_err < 1e-4);
      CHECK(r.max_J_err < 1e-3);
    }
}
