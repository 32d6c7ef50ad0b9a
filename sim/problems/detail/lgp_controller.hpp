#pragma once
// LgpBipedController: what drives an LGP biped (lgp_biped.hpp) through one episode, a part of
// the episode's composition (LgpBipedProblem::run_trial) next to the stop rules and the
// measures. Built in the start pose, it commands the motors before each physics step and
// looks at the robot after it; it counts its program runs for the measures. The two papers'
// controllers: OpenLoopStatesController (Paper II, lgp_open_loop.hpp) and
// ClosedLoopSignumController (Paper III, lgp_closed_loop.hpp).
#include <cstddef>
#include <map>
#include <string>

#include "algorithms/lgp/vrm.hpp"
#include "sim/robots/biped.hpp"

namespace evo::sim::detail {

class LgpBipedController {
 public:
  virtual ~LgpBipedController() = default;

  /// Sets the motors' commands for physics step `step` (0 the episode's first).
  virtual void before_step(long step, BipedData& data) = 0;
  /// After the physics step (not after one that blew up).
  virtual void after_step(const BipedData& data) = 0;
  /// Whether the commands have come to a fixed point: they stay as they are while the robot
  /// stays at rest (the rest rule reads it).
  virtual bool at_fixed_point() const = 0;
  /// Writes effective_length (instructions run per program run, 0 without a run),
  /// program_runs and the controller's own measures into `m`.
  virtual void write(std::map<std::string, double>& m) const {
    m["effective_length"] =
        program_runs_ > 0 ? effective_instructions_ / static_cast<double>(program_runs_) : 0.0;
    m["program_runs"] = static_cast<double>(program_runs_);
  }

 protected:
  /// Runs `program` on `registers` and counts the run.
  void run(const algorithms::lgp::Program& program, double* registers) {
    algorithms::lgp::run(program, registers);
    effective_instructions_ += static_cast<double>(program.size());
    ++program_runs_;
  }

 private:
  double effective_instructions_{0.0};
  long program_runs_{0};
};

}  // namespace evo::sim::detail
