// The Evaluator seen by Ceres: one residual block per experiment, over the one parameter block of
// scaled free parameters, and the evaluation callback that runs all simulations of a point (and
// of its finite-difference neighbours) as one batch before Ceres asks the blocks one by one
// (ceres/evaluation_callback.h). A block whose simulation failed returns false: Ceres rejects
// the trial step and shrinks the trust region (calibrate.hpp).
//
// Example (local_fit.cpp):
//   BatchCallback batch(ev, z);                 // po.evaluation_callback = &batch
//   problem.AddResidualBlock(new ExperimentCost(ev, e), nullptr, z.data());
#pragma once

#include "calib/fit/evaluator.hpp"

#include <ceres/ceres.h>
#include <ceres/evaluation_callback.h>

#include <cstddef>
#include <vector>

namespace calib::fit {

// One residual block = one experiment; values come from the shared Evaluator.
class ExperimentCost final : public ceres::CostFunction {
 public:
  ExperimentCost(Evaluator& ev, std::size_t e) : ev_(ev), e_(e) {
    set_num_residuals(static_cast<int>(ev.experiment(e).y.size()));
    mutable_parameter_block_sizes()->push_back(ev.nfree());
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const std::vector<double> z(parameters[0], parameters[0] + ev_.nfree());
    if (!ev_.residuals(e_, z, residuals)) return false;  // failed run: Ceres rejects the step
    if (jacobians && jacobians[0] && !ev_.jacobian(e_, z, jacobians[0])) return false;
    return true;
  }

 private:
  Evaluator& ev_;
  std::size_t e_;
};

// Runs all experiments (and the finite-difference neighbours) of a point in one parallel batch
// before Ceres asks the residual blocks one by one (ceres/evaluation_callback.h).
class BatchCallback final : public ceres::EvaluationCallback {
 public:
  BatchCallback(Evaluator& ev, const std::vector<double>& z) : ev_(ev), z_(z) {}
  void PrepareForEvaluation(bool evaluate_jacobians, bool /*new_evaluation_point*/) override {
    ev_.prepare(z_, evaluate_jacobians);
  }

 private:
  Evaluator& ev_;
  const std::vector<double>& z_;
};

}  // namespace calib::fit
