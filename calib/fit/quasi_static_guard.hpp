// The fit's quasi-static guard (definition.hpp, ExperimentDef::QuasiStatic): every experiment of
// a stage judged at the stage's start - "stop" experiments whose run stops being quasi-static
// inside the measured points refuse the fit (QuasiStaticError), "valid_range" ones lose the
// points at and past that abscissa for the stage - and again at the stage's solution, where a
// loss is refused or flagged. The verdicts the stage started with go into the checkpoint, so a
// resumed stage keeps its point set.
//
// Example (calibrate.cpp):
//   GuardVerdicts g = judge_at(probe, table.free_scaled());
//   st.quasi_static = apply_guard(stage.name, stage_experiments, g);
#pragma once

#include "calib/fit/calibrate.hpp"
#include "calib/fit/evaluator.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace calib::fit {

// Verdicts per experiment: the abscissa from which its run is not quasi-static (+infinity:
// quasi-static throughout) and why.
struct GuardVerdicts {
  std::vector<double> until;
  std::vector<std::string> reason;
};

// The checkpoint's form ({"until": [... null for +infinity], "reason": [...]}) and back.
nlohmann::json guard_json(const GuardVerdicts& g);
GuardVerdicts guard_from(const nlohmann::json& j);

// Every experiment's verdict at z (the Evaluator's cached runs).
GuardVerdicts judge_at(Evaluator& ev, const std::vector<double>& z);

// At the stage's start: "stop" experiments with measured points at or past the strain of loss
// refuse the fit; "valid_range" ones lose those points for the whole stage (flags returned).
std::vector<QuasiStaticFlag> apply_guard(const std::string& stage,
                                         std::vector<PreparedExperiment>& ex,
                                         const GuardVerdicts& g);

// At the stage's solution, on the points fitted: a loss inside them refuses ("stop") or is
// flagged ("valid_range", into st.quasi_static).
void check_solution(StageResult& st, const std::vector<PreparedExperiment>& ex,
                    const GuardVerdicts& g);

}  // namespace calib::fit
