// Shared by the rubber-law tests of models_tests (laws, rubber_law, yeoh).
#pragma once

namespace models_test {

// The largest |entry| of an Eigen matrix or array: the norm the law checks compare in.
double max_abs(const auto& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace models_test
