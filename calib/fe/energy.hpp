// Energy bookkeeping of an explicit run (docs/theory.md 6.5, LS-DYNA glstat conventions).
// All quantities in mJ, all at the integer time t^n once a cycle has finished:
//   kinetic   1/2 m |v_mean|^2 with v_mean = (v^(n-1/2) + v^(n+1/2)) / 2, consistent with the
//             trapezoidal work sums below (balance exact to O(dt^2));
//   internal  per set, sum of 1/2 (f_int^(n-1) + f_int^n) . du^(n-1/2) (incl. bulk viscosity);
//   hourglass, contact (walls/contact incl. friction), damping (dissipated by mass damping);
//   external  loads, prescribed-motion and fixed-DOF reactions, wall work on the model.
// Balance: error = (kinetic + internal + hourglass + contact + damping) - initial - external.
#pragma once

#include <string>
#include <vector>

namespace calib::fe {

struct EnergyReport {
  double kinetic = 0.0;
  double internal = 0.0;                 // sum over sets
  std::vector<double> internal_per_set;  // same order as Model::sets()
  std::vector<double>
      contact_per_constraint;  // contact + external work reported by each constraint
  double hourglass = 0.0;
  double contact = 0.0;
  double damping = 0.0;
  double external = 0.0;
  double initial = 0.0;  // kinetic + internal at t = 0
  double scale = 0.0;    // largest |energy| seen so far (normalises the error)

  double total() const { return kinetic + internal + hourglass + contact + damping; }
  double balance_error() const { return total() - initial - external; }
  // LS-DYNA "energy ratio" total / (initial + external); 1 when balanced.
  double ratio() const {
    const double d = initial + external;
    return d != 0.0 ? total() / d : 1.0;
  }
  // |balance error| / largest energy seen: robust when initial + external is ~0 early on.
  double relative_error() const {
    return scale > 0.0 ? (balance_error() < 0 ? -balance_error() : balance_error()) / scale : 0.0;
  }
};

}  // namespace calib::fe
