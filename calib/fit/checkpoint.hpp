// The fit's checkpoint, OUT/checkpoint.json, rewritten atomically after every iteration and
// every stage so that `calib fit --resume` continues a killed fit where it stood (RunOptions):
//   {"definition": the fit definition it belongs to, "stage": index of the running stage,
//    "completed": [one object per finished stage (completed_stage_json)],
//    "total_iterations", "wall_s",
//    "current": {"values", "radius", "iterations", "history", "initial_cost", "global_done",
//                "failed_points", "quasi_static"}   while a stage runs, or
//    "finished": true/false                          after a stage}.
//
// Example (calibrate.cpp):
//   json ck = read_checkpoint(out / "checkpoint.json", def);   // --resume
//   int stage = ck.at("stage").get<int>();
#pragma once

#include "calib/fit/calibrate.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <vector>

namespace calib::fit {

// An iteration history and back (the checkpoint's "history" arrays).
nlohmann::json history_json(const std::vector<IterationRecord>& h);
std::vector<IterationRecord> history_from(const nlohmann::json& a);

// A finished stage as the checkpoint's "completed" array holds it.
nlohmann::json completed_stage_json(const StageResult& s);

// The checkpoint at `path` for --resume. Throws std::invalid_argument when it is absent,
// unreadable or belongs to another fit definition than def.
nlohmann::json read_checkpoint(const std::filesystem::path& path, const FitDefinition& def);

// What every checkpoint holds: the definition, the running stage (or the next one), the
// completed stages, the iteration count and the wall time so far.
struct CheckpointHead {
  const nlohmann::json& definition;
  std::size_t stage = 0;
  const nlohmann::json& completed;
  int total_iterations = 0;
  double wall_s = 0.0;
};

// During a stage: the head and the stage's "current" state.
void write_running_checkpoint(const std::filesystem::path& path, const CheckpointHead& head,
                              const nlohmann::json& current);
// After a stage: the head (stage = the next one) and whether the fit is finished.
void write_stage_done_checkpoint(const std::filesystem::path& path, const CheckpointHead& head,
                                 bool finished);

}  // namespace calib::fit
