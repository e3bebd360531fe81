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
inline UniaxialBlock make_uniaxial(Model& model, BlockSpec spec, VelocityHistory v, const RubberLaw& law = kRubber) {
  UniaxialBlock b{add_block(model.nodes(), spec), {}, {}, spec.lx, spec.ly, spec.lz};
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
