#include "calib/fit/checkpoint.hpp"

#include "calib/io/atomic_file.hpp"

#include <fstream>
#include <stdexcept>
#include <string>

namespace calib::fit {
namespace {

using nlohmann::json;

json head_json(const CheckpointHead& h) {
  return {{"definition", h.definition},
          {"stage", h.stage},
          {"completed", h.completed},
          {"total_iterations", h.total_iterations},
          {"wall_s", h.wall_s}};
}

}  // namespace

json history_json(const std::vector<IterationRecord>& h) {
  json a = json::array();
  for (const auto& r : h)
    a.push_back({{"iteration", r.iteration},
                 {"cost", r.cost},
                 {"step_norm", r.step_norm},
                 {"elapsed_s", r.elapsed_s},
                 {"values", r.values}});
  return a;
}

std::vector<IterationRecord> history_from(const json& a) {
  std::vector<IterationRecord> h;
  for (const auto& r : a)
    h.push_back({r.at("iteration").get<int>(), r.at("cost").get<double>(),
                 r.at("step_norm").get<double>(), r.at("elapsed_s").get<double>(),
                 r.at("values").get<std::vector<double>>()});
  return h;
}

json completed_stage_json(const StageResult& s) {
  return {{"name", s.name},
          {"values", s.parameters.values()},
          {"initial_cost", s.initial_cost},
          {"cost", s.cost},
          {"iterations", s.iterations},
          {"failed_points", s.failed_points},
          {"fd_shrinks", s.fd_shrinks},
          {"jacobian_restarts", s.jacobian_restarts},
          {"converged", s.converged},
          {"message", s.message},
          {"global_method", s.global_method},
          {"wall_s", s.wall_s},
          {"history", history_json(s.history)}};
}

json read_checkpoint(const std::filesystem::path& path, const FitDefinition& def) {
  json ck;
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--resume: no checkpoint at " + path.string());
  try {
    in >> ck;
  } catch (const json::exception& e) {
    throw std::invalid_argument("--resume: unreadable checkpoint " + path.string() + ": " +
                                e.what());
  }
  if (ck.value("definition", json()) != def.source)
    throw std::invalid_argument("--resume: checkpoint " + path.string() +
                                " belongs to a different fit definition");
  return ck;
}

void write_running_checkpoint(const std::filesystem::path& path, const CheckpointHead& head,
                              const json& current) {
  json j = head_json(head);
  j["current"] = current;
  io::write_file_atomically(path, j.dump(1));
}

void write_stage_done_checkpoint(const std::filesystem::path& path, const CheckpointHead& head,
                                 bool finished) {
  json j = head_json(head);
  j["finished"] = finished;
  io::write_file_atomically(path, j.dump(1));
}

}  // namespace calib::fit
