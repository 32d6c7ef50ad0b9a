#pragma once
// OpenLoopStatesController: Paper II's open-loop LGP controller (lgp.biped12; the file
// comment of lgp_biped.hpp). One program run = one move: the io and calculation registers
// get the current target state, the final calculation registers are the next one
// (next_open_loop_state), which the joints approach in servo-target mode, each at its preset
// speed or, with synchronised_moves, all arriving together. A move ends when every joint is
// within move_tolerance of its target or after move_max_steps steps. The states visited are
// kept as hashes: the state map's fixed point (the rest rule) and the measure state_period.
#include <cstdint>
#include <vector>

#include "sim/problems/detail/lgp_biped_settings.hpp"
#include "sim/problems/detail/lgp_controller.hpp"

namespace evo::sim::detail {

class OpenLoopStatesController final : public LgpBipedController {
 public:
  /// In the start pose: the effective `program` on registers of `file`, from the start
  /// `state` (register units) and servo `targets` (rad), num_dofs each; `steps` the episode's
  /// length (for the state history's capacity). The arguments must outlive the controller.
  OpenLoopStatesController(const LgpBipedSettings& settings, const algorithms::lgp::RegisterFile& file,
                           const algorithms::lgp::Program& program, std::vector<double> state,
                           std::vector<double> targets, long steps);

  /// Starts the next move when the last one has ended; with synchronised_moves sets this
  /// step's share of the move.
  void before_step(long step, BipedData& data) override;
  /// Ends the move once every joint reached its target or move_max_steps have passed.
  void after_step(const BipedData& data) override;
  /// The last move's state is the one before it.
  bool at_fixed_point() const override;
  /// Adds state_period: the period of the state sequence at its end, 1 for a fixed point, k
  /// for a cycle of k states, 0 if the last state had not occurred before.
  void write(std::map<std::string, double>& m) const override;

 private:
  std::uint64_t state_hash() const;

  const LgpBipedSettings& settings_;
  const algorithms::lgp::RegisterFile& file_;
  const algorithms::lgp::Program& program_;
  std::vector<double> registers_;
  std::vector<double> state_;    // the state the program maps to the next one, register units
  std::vector<double> targets_;  // the servo targets of that state, rad
  std::vector<std::uint64_t> visited_;  // the hashes of the states visited, the start state first
  bool need_move_{true};
  long move_step_{0};  // steps into the move
  // synchronised_moves: the targets the move starts from, this step's, and its length in steps.
  std::vector<double> move_from_, move_targets_;
  long move_steps_{1};
};

}  // namespace evo::sim::detail
