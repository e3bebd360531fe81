// Shared builders for the static-path tests: the uniaxial block with symmetry on three faces
// (free lateral faces), loaded by a prescribed velocity on the xmax face as for an explicit run.
#pragma once

#include "calib/fe/model.hpp"
#include "calib/fe/static/static_solver.hpp"
#include "models/homogeneous.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace calib::fe::test {

inline bool verbose() { return std::getenv("CALIB_TEST_VERBOSE") != nullptr; }

inline const models::MooneyRivlin027<double> kRubber{0.5, 4.2, 0.495};  // [KM07] Table 1 order

struct UniaxialBlock {
  Block blk;
  NodeSet end, base;
  double L, W, H;
};

// lx x ly x lz block, symmetric on xmin/ymin/zmin, xmax face moving at `v` (mm/ms).
// distortion > 0: interior nodes moved at random (before the hexes read their reference
// geometry, so the distorted mesh is the stress-free reference).
inline UniaxialBlock make_uniaxial(Model& model, BlockSpec spec, VelocityHistory v,
                                   const RubberLaw& law = kRubber, double distortion = 0.0) {
  UniaxialBlock b{add_block(model.nodes(), spec), {}, {}, spec.lx, spec.ly, spec.lz};
  if (distortion > 0) distort(model.nodes(), b.blk.interior_nodes(), distortion, 7);
  model.add_hexes("rubber", b.blk.hexes, law, 1.02e-3);
  model.bc().fix(b.blk.face(Face::xmin), kDofX);
  model.bc().fix(b.blk.face(Face::ymin), kDofY);
  model.bc().fix(b.blk.face(Face::zmin), kDofZ);
  b.end = b.blk.face(Face::xmax);
  b.base = b.blk.face(Face::xmin);
  model.bc().prescribe_velocity(b.end, 0, std::move(v));
  return b;
}

inline double closed_form_P(double lam) {
  return models::homogeneous_compressible(models::Mode::uniaxial, kRubber, lam).P;
}
inline double closed_form_l2(double lam) {
  return models::homogeneous_compressible(models::Mode::uniaxial, kRubber, lam).l2;
}

}  // namespace calib::fe::test
