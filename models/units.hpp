// calib's one consistent unit system, used everywhere inside the code.
//
//   length mm, time ms, mass g  =>  force N (g mm / ms^2), stress MPa (N/mm^2),
//   energy mJ (N mm), velocity mm/ms (= m/s), density g/mm^3.
//
// Inputs declare their units and are converted to these on reading (calib/io); exported
// cards state the system they are written in. Source: docs/theory.md preamble.
#pragma once

namespace calib::units {

inline constexpr const char* kSystemName = "mm-ms-g-N-MPa-mJ";

// Conversions *into* the internal system: value_internal = value_given * factor.
inline constexpr double kg_per_m3 = 1.0e-6;  // 1 kg/m^3 = 1e-6 g/mm^3 (1020 kg/m^3 = 1.02e-3)
inline constexpr double m_per_s = 1.0;       // 1 m/s = 1 mm/ms
inline constexpr double kg = 1.0e3;          // g
inline constexpr double joule = 1.0e3;       // mJ
inline constexpr double GPa = 1.0e3;         // MPa
inline constexpr double kPa = 1.0e-3;        // MPa
inline constexpr double Pa = 1.0e-6;         // MPa
inline constexpr double psi = 6.894757293168361e-3;  // MPa (1 lbf/in^2)
inline constexpr double kgf_per_cm2 = 0.0980665;     // MPa (Treloar's tables)
inline constexpr double kN = 1.0e3;                  // N
inline constexpr double micro_s = 1.0e-3;            // ms

}  // namespace calib::units
