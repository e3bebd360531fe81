// The one exception type of the explicit engine. A failed run must stop loudly and say where
// (which node or element, which set, at what time) instead of returning a garbage curve:
// the calibration loop catches it and rejects the parameter step (ceres: cost function
// returns false), the user reads the message.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace calib::fe {

class SimulationFailure : public std::runtime_error {
 public:
  enum class Kind { negative_jacobian, not_finite, time_step_too_small, energy_balance, setup };

  SimulationFailure(Kind kind, std::string where, std::int64_t entity, double time,
                    const std::string& what)
      : std::runtime_error(what),
        kind_(kind),
        where_(std::move(where)),
        entity_(entity),
        time_(time) {}

  Kind kind() const { return kind_; }
  const std::string& where() const { return where_; }  // set / constraint / "nodes"
  std::int64_t entity() const { return entity_; }  // element or node index (0-based), -1 if none
  double time() const { return time_; }            // ms

 private:
  Kind kind_;
  std::string where_;
  std::int64_t entity_;
  double time_;
};

}  // namespace calib::fe
