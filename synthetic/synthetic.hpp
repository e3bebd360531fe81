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

// y_i <- y_i (1 + sigma z_i), z_i standard normal from std::mt19937 (exactly specified by the
// standard) through Box-Muller (our own, because std::normal_distribution is not specified
// bit-for-bit across library versions); the first point (zero load) is left as is.
// Deterministic for a given seed on every platform.
void add_multiplicative_noise(Curve& c, const std::string& column, double sigma,
                              std::uint32_t seed);

}  // namespace calib::specimens
