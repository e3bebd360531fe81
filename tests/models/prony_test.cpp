// The Prony series on the isochoric stress (models/prony.hpp) at the material point
// (models/viscoelastic_point.hpp) against independent references (docs/theory.md 1.9):
//   * relaxation after a step: the closed form P(t) = P0 [1 - sum g_i (1 - exp(-t / tau_i))]
//     (with C constant after the step, h_i = g_i (1 - exp(-t/tau_i)) S_D and DEV S_D = S_D);
//   * constant-rate uniaxial tension and compression: SUNDIALS CVODE (BDF, rtol 1e-10) on the
//     same evolution equations dh_i/dt = (g_i S_D(C(t)) - h_i) / tau_i with C(t) evaluated
//     continuously, against the discrete exact-exponential update at 0.1 %;
//   * the long-term material (long_term_material) against the fully relaxed point.
#include "models/mooney_rivlin.hpp"
#include "models/prony.hpp"
#include "models/viscoelastic_point.hpp"
#include "models/yeoh.hpp"

#include <catch2/catch.hpp>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <vector>

using namespace calib::models;

namespace {

PronySeries<double> two_terms() {
  PronySeries<double> p;
  p.n = 2;
  p.g = {0.25, 0.15, 0, 0};
  p.tau = {0.5, 20.0, 1, 1};  // ms
  return p;
}

// Uniaxial incompressible stretches.
std::array<double, 3> uni(double l) { return {l, 1.0 / std::sqrt(l), 1.0 / std::sqrt(l)}; }

// CVODE reference: state y = (h_i)_{11,22,33} for each term, lambda(t) = 1 + rate t.
struct OdeData {
  MooneyRivlinSplit<double> law;
  PronySeries<double> p;
  double rate;
};

int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  const auto* d = static_cast<const OdeData*>(user);
  const auto l = uni(1.0 + d->rate * t);
  const auto S0 = detail::diag_pk2(d->law, detail::Diag<double>{l[0], l[1], l[2]});
  const auto sd = detail::dev_diag(S0, detail::Diag<double>{l[0], l[1], l[2]});
  const double* h = N_VGetArrayPointer(y);
  double* hd = N_VGetArrayPointer(ydot);
  for (int i = 0; i < d->p.n; ++i)
    for (int k = 0; k < 3; ++k) hd[3 * i + k] = (d->p.g[i] * sd[k] - h[3 * i + k]) / d->p.tau[i];
  return 0;
}

// Nominal stress from h at lambda (same algebra as the point: S = S0 - DEV sum h).
double stress_from(const OdeData& d, double lambda, const double* h) {
  const auto l = uni(lambda);
  const detail::Diag<double> L{l[0], l[1], l[2]};
  const auto S0 = detail::diag_pk2(d.law, L);
  detail::Diag<double> H{0, 0, 0};
  for (int i = 0; i < d.p.n; ++i)
    for (int k = 0; k < 3; ++k) H[k] += h[3 * i + k];
  const auto dH = detail::dev_diag(H, L);
  const double S1 = S0[0] - dH[0], S3 = S0[2] - dH[2];
  return (l[0] * l[0] * S1 - l[2] * l[2] * S3) / l[0];
}

std::vector<double> cvode_reference(const OdeData& d, const std::vector<double>& times) {
  sundials::Context ctx;
  const int n = 3 * d.p.n;
  N_Vector y = N_VNew_Serial(n, ctx);
  N_VConst(0.0, y);
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, rhs, 0.0, y);
  CVodeSStolerances(mem, 1e-10, 1e-14);
  CVodeSetUserData(mem, const_cast<OdeData*>(&d));
  CVodeSetMaxNumSteps(mem, 100000);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  CVodeSetLinearSolver(mem, LS, A);
  std::vector<double> out;
  for (double t : times) {
    if (t > 0.0) {
      sunrealtype tr = 0.0;
      REQUIRE(CVode(mem, t, y, &tr, CV_NORMAL) >= 0);
    }
    out.push_back(stress_from(d, 1.0 + d.rate * t, N_VGetArrayPointer(y)));
  }
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  CVodeFree(&mem);
  return out;
}

}  // namespace

TEST_CASE("Prony relaxation after a step follows the closed form", "[prony]") {
  // Step at t = 0 (the first state has h = 0), then hold: the update is exact for any dt.
  const auto p = two_terms();
  for (double lambda : {0.5, 1.5, 3.0}) {
    std::vector<double> t{0.0}, l{lambda};
    for (double tt = 0.05; tt <= 100.0; tt *= 1.3) t.push_back(tt), l.push_back(lambda);
    const auto mr = MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
    const auto yeoh = Yeoh<double>::from_nu(0.6, -0.02, 0.003, 0.495);
    const auto P_mr = viscoelastic_incompressible(Mode::uniaxial, mr, p, t, l);
    const auto P_y = viscoelastic_incompressible(Mode::planar, yeoh, p, t, l);
    const double P0_mr = nominal_stress_incompressible(Mode::uniaxial, 0.5, 4.2, lambda);
    const double P0_y = viscoelastic_incompressible(Mode::planar, yeoh, p, std::vector<double>{0.0},
                                                    std::vector<double>{lambda})[0];
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double g = p.relaxation(t[k]);
      CHECK(P_mr[k] == Approx(P0_mr * g).epsilon(1e-12));
      CHECK(P_y[k] == Approx(P0_y * g).epsilon(1e-12));
    }
  }
}

TEST_CASE("Prony constant-rate tension and compression agree with CVODE", "[prony]") {
  // Rates so that the ramp lasts 0.2 .. 50 tau_1: every regime from glassy to relaxed.
  const auto p = two_terms();
  const auto law = MooneyRivlinSplit<double>::from_nu(0.5, 4.2, 0.495);
  for (double lambda_end : {2.0, 0.4})
    for (double duration : {0.1, 2.0, 25.0}) {
      OdeData d{law, p, (lambda_end - 1.0) / duration};
      std::vector<double> t, l;
      const int n = 2000;  // steps of the discrete update
      for (int k = 0; k <= n; ++k) {
        t.push_back(duration * k / n);
        l.push_back(1.0 + d.rate * t.back());
      }
      const auto P = viscoelastic_incompressible(Mode::uniaxial, law, p, t, l);
      std::vector<double> ts;
      for (int k = 1; k <= 10; ++k) ts.push_back(duration * k / 10);
      const auto ref = cvode_reference(d, ts);
      for (int k = 0; k < 10; ++k) {
        INFO("lambda_end " << lambda_end << " duration " << duration << " t " << ts[k]);
        const double Pk = P[(k + 1) * n / 10];
        // 0.1 %: the step is 1/2000 of the ramp; the update's error is O(dt^2) of the
        // curvature of S_D in time (measured below 1e-5 relative).
        CHECK(std::abs(Pk - ref[k]) <= 1e-3 * std::abs(ref[k]));
      }
      // And the elastic limit is left: the rate-dependent stress exceeds the long-term one.
      const double P_inf =
          (1.0 - p.g_sum()) * nominal_stress_incompressible(Mode::uniaxial, 0.5, 4.2, lambda_end);
      CHECK(std::abs(P.back()) > std::abs(P_inf) * 1.01);
    }
}

TEST_CASE("Prony long-term material is the relaxed point", "[prony]") {
  MaterialSet m;
  m.form = RubberForm::split;
  m.prony_terms = 2;
  m.prony_g1 = 0.25, m.prony_g2 = 0.15;
  m.prony_tau1_ms = 0.5, m.prony_tau2_ms = 20.0;
  REQUIRE(!prony_error(m));
  const auto lt = long_term_material(m);
  const auto law = MooneyRivlinSplit<double>::from_material(m);
  const auto law_lt = MooneyRivlinSplit<double>::from_material(lt);
  // Same bulk modulus, shear scaled by g_inf = 0.6.
  CHECK(law_lt.bulk_modulus() == Approx(law.bulk_modulus()).epsilon(1e-12));
  CHECK(law_lt.shear_modulus() == Approx(0.6 * law.shear_modulus()).epsilon(1e-12));
  // Hold for 1000 tau_2: the compressible point relaxes to the long-term law's state.
  const auto p = prony_series(m);
  const auto r = viscoelastic_compressible(Mode::uniaxial, law, p, {0.0, 2e4}, {1.8, 1.8});
  const auto e = homogeneous_compressible(Mode::uniaxial, law_lt, 1.8);
  CHECK(r.P.back() == Approx(e.P).epsilon(2e-4));
}

TEST_CASE("Prony admissibility names the rule", "[prony]") {
  MaterialSet m;
  m.prony_terms = 1;
  m.prony_g1 = 0.2;
  REQUIRE(prony_error(m));  // MAT_027 couples volume and shape
  CHECK(prony_error(m)->find("split") != std::string::npos);
  m.form = RubberForm::split;
  CHECK(!prony_error(m));
  m.prony_g1 = -0.1;
  CHECK(prony_error(m)->find("prony_g1") != std::string::npos);
  m.prony_g1 = 0.6, m.prony_terms = 2, m.prony_g2 = 0.5;
  CHECK(prony_error(m)->find("sum") != std::string::npos);
  m.prony_g2 = 0.1, m.prony_tau2_ms = 0.0;
  CHECK(prony_error(m)->find("prony_tau2_ms") != std::string::npos);
  m.prony_terms = 5;
  CHECK(prony_error(m));
}
