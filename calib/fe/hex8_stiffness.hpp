// Consistent (exact) tangent stiffness of the F-bar 8-node hex of HexSet (docs/theory.md 4.5):
// K = d f_int / d x, the Hessian of the discrete energy Pi = sum_g w_g W(C_bar_g) whose gradient
// is the internal force of HexSet::add_forces (hex8.cpp), for every law of models::RubberLaws, at
// the current configuration, without bulk viscosity (v = 0: the static path of calib/fe/static).
//
// Analytic linearisation in spatial form (de Souza Neto, Peric, Dutko & Owen 1996, IJSS 33,
// "F-bar" consistent tangent; Simo & Hughes 1998 / Simo-Taylor-Pister 1985 for the mean
// dilatation variant; push-forward notation of Bonet & Wood, "Nonlinear continuum mechanics
// for finite element analysis", 2nd ed., ch. 6-7). With F_bar = alpha F, alpha = (theta/J)^(1/3),
// theta = v / V0, and the spatial gradient h = dF F^-1 of a virtual displacement at a Gauss
// point (grad N_a in the current configuration: g_a = F^-T grad0 N_a),
//   dF_bar F_bar^-1 = h_bar = h + beta I,   beta = (m - tr h) / 3,   m = dv / v,
//   dPi  = sum_g w tau_bar : h_bar                       (tau_bar = F_bar S F_bar^T, Kirchhoff)
//   for two variations (h1, beta1), (h2, beta2) of the nodal positions,
//   ddPi = sum_g w [ sym h_bar1 : c : sym h_bar2 + tau_bar : (h2^T h1)
//                    + 2 (beta2 tau_bar : h1 + beta1 tau_bar : h2 + s beta1 beta2) + (s/3) tr(h1
//                    h2) ]
//          + p_bar (d2v - v m1 m2),   d2v = sum_g w J [tr h1 tr h2 - tr(h1 h2)],
// with c the Kirchhoff spatial tangent of the law at F_bar (push-forward of 4 d2W/dCdC),
// s = tr tau_bar and p_bar = sum_g w s / (3 v). The bilinear forms are written out in
// hex8_stiffness.cpp. The element stiffness is symmetric (a Hessian) and is verified against
// central differences of HexSet::add_forces (tests/fe_static/stiffness_test.cpp).
//
// The explicit kernel is not touched: this is a separate, scalar, per-element code path that
// reads only HexSet's public connectivity and law and the nodes' reference coordinates.
//
// Example:
//   HexMatrix K;
//   for_each_hex_stiffness(rubber, nodes, [&](std::size_t e, const HexMatrix& Ke) { ... });
#pragma once

#include "calib/fe/hex8.hpp"

#include <array>
#include <cstddef>
#include <functional>

namespace calib::fe {

using HexCoords = std::array<std::array<double, 3>, 8>;  // [node a][component i], LS-DYNA order
using HexMatrix = std::array<double, 24 * 24>;           // row-major, row/column 3 a + i
using HexVector = std::array<double, 24>;

// K[(3a + i) * 24 + 3b + j] = d f_int,ai / d x_bj of one element with reference coordinates X
// and current coordinates x (f_int = the force the element's stress exerts on its nodes'
// internal-force vector, i.e. what HexSet::add_forces subtracts from nodes.f). Optionally also
// its internal force f (no bulk viscosity). Returns false if a Gauss-point Jacobian is not
// positive (K is then unspecified).
bool hex_element_stiffness(const RubberLaw& law, const HexCoords& X, const HexCoords& x,
                           HexMatrix& K, HexVector* f = nullptr);

// Element stiffnesses of every element of `set` at nodes.x (reference geometry from nodes.X),
// handed to sink(element index, K) in element order. Returns false at the first element with a
// non-positive Gauss-point Jacobian, `bad_element` (if given) naming it.
bool for_each_hex_stiffness(const HexSet& set, const Nodes& nodes,
                            const std::function<void(std::size_t, const HexMatrix&)>& sink,
                            std::size_t* bad_element = nullptr);

}  // namespace calib::fe
