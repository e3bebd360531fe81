// Synthetic "laboratory" curves from a known material (experiments/tyre_synthetic): the virtual
// tests run with Table 1 of [KM07] and seeded multiplicative Gaussian noise on the measured
// column. They exist to test the calibration (does the fit recover the parameters it was made
// from?), never as measured data.
#pragma once

#include "specimens/specimen.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace calib::specimens {

// Points per synthetic curve. A laboratory logger records hundreds of points per test; the
// set had 41 until where the fits' own standard errors showed that 41 points at 2 %
// noise cannot determine A1 to the calibration issue's 3 %: with 3 x 41 quasi-static points the
// Cramer-Rao (linearised covariance) standard error of A1 is 3.8 %, so any unbiased estimator
// misses 3 % with probability ~43 %. The error falls as 1/sqrt(n): 401 points give ~1.2 %
// (3 % is then 2.5 standard errors). Chosen from that bound, before any fit on the new set.
inline constexpr int kSyntheticPoints = 401;

// The five tests of the synthetic set, in file order.
std::vector<Test> synthetic_tests();
// The measured column of a test's curve: "stress" (quasi-static) or "load" (impacts).
std::string measured_column(Test t);
// The columns a synthetic CSV keeps: abscissa, measured column, time.
std::vector<std::string> synthetic_columns(Test t);
// Table 1 of [KM07]: A1 0.5, A2 4.2, nu 0.495, E 250 MPa, A 3 mm^2, angle atan(1/3), rho0 1020.
models::MaterialSet table1_material();

// The rate-dependent set experiments/tyre_synthetic_rate (`calib make-synthetic --rate`): Table 1
// as the instantaneous constants of the split law plus two Prony terms (models/prony.hpp), one
// the impacts see (tau1 0.3 ms: the gas gun loads for ~0.3 ms, the drop hammer for ~2 ms) and
// one the quasi-static tests see at their laboratory speeds (tau2 3 s: a tension_y pull to 110 %
// lasts 4.1 s at 10 mm/s and 410 s at 0.1 mm/s), g1 0.3, g2 0.2 (long-term fraction 0.5).
models::MaterialSet table1_rate_material();
// One test of the rate set: the test, its laboratory speed (mm/s, Setup::test_speed in mm/ms
// times 1e3; 0 for impacts, which run at their own speed), its file stem and the run's speed
// (mm/ms, Setup::speed; 0: Setup::fast's). tension_y and the compression prism run at twice
// Setup::fast's speed (20 and 4 m/s): a Prony run costs ~4x an elastic one, and the guard still
// passes with room (excess KE / IE <= 1.1 % against 2 %, the slow compression). tension_x runs
// at half its 5 m/s: at 5 m/s the softer long-term rubber of a fit's intermediate stage trips the
// guard (excess KE / IE 2.2 % at 4 % strain, the first strain judged).
struct RateTest {
  Test test;
  double test_speed_mm_per_s;
  std::string stem;
  double run_speed = 0.0;
};
// Laboratory speeds of the rate set's quasi-static tests (mm/s).
inline constexpr double kSlowTestSpeed = 0.1, kFastTestSpeed = 10.0;
// tension_x (slow), tension_y and the compression prism at both speeds, the two impacts.
std::vector<RateTest> rate_tests();

// y_i <- y_i (1 + sigma z_i), z_i standard normal from std::mt19937 (exactly specified by the
// standard) through Box-Muller (our own, because std::normal_distribution is not specified
// bit-for-bit across library versions); the first point (zero load) is left as is.
// Deterministic for a given seed on every platform.
void add_multiplicative_noise(Curve& c, const std::string& column, double sigma,
                              std::uint32_t seed);

}  // namespace calib::specimens
