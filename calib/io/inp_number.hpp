// Reals on the free-format (comma-separated) data lines of Abaqus / CalculiX input: the one
// spelling of the material cards (calib/io/abaqus_cards.hpp) and of the ccx decks
// (decks/calculix.hpp).
//
// A real always carries a decimal point, before the exponent if there is one ("3.", "1.e+15";
// "1.5e-05" has one): ccx's *SPRING tells a DOF line from a data line by it (CalculiX manual
// "*SPRING"), and Abaqus reads either. Zero (also -0) is "0.".
//   significant_digits 0: the shortest text that reads back to the same double (std::to_chars),
//     for the material cards, whose data lines have no field width that matters;
//   significant_digits n > 0: %.ng, for ccx, which reads a real from at most 20 characters of
//     a field (n = 13 fits "-1.234567890123e-100", decks/calculix.cpp).
// Throws std::invalid_argument for NaN or infinity (no input format reads them).
//
// Example
//   calib::io::inp_number(0.5)                // "0.5"
//   calib::io::inp_number(210000.0)           // "210000."
//   calib::io::inp_number(1.0 / 3.0, 13)      // "0.3333333333333"
#pragma once

#include <string>

namespace calib::io {

std::string inp_number(double v, int significant_digits = 0);

}  // namespace calib::io
