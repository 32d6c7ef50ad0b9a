#pragma once
// The operator evaluator (Papers I and VII: evaluations on the physical robot, a person
// placing it, starting the gait and reading the photocell): `evo worker --operator`.
//
// OperatorProblem wraps a registered problem: it keeps the problem's name and schema and
// validates genomes with it, but instead of simulating it shows the genome to an operator
// (a GAIT genome in the gait text format below; other genomes as protobuf text), optionally
// writes that text to a file or serial device named on the command line (--gait-out), and
// asks for the outcome, one line: a time T in seconds (the finish line was reached through
// the gate), "fell", or "missed" (the gate was missed). Bad input is refused with a reason
// and asked again. Fitness as Paper VII: T_SG / T, 0 for a fall, 0.1 for a missed gate; T_SG
// is the operator's own measurement of the standard gait (--t-sg, default Paper VII's
// 36.4 s). End of input throws, and the worker reports the task as failed.
// The worker holds one task at a time (window 1) and asks the coordinator for a lease of
// kOperatorLeaseSeconds per task (`--lease S` sets another), whatever the job's
// dispatch.lease_seconds; dispatch.workers pins a job's tasks to named operator workers.
//
// Gait text format (one state a line, set values in servo order, then the ramp):
//   gait <N states> <K servos>
//   state 1: 9 11 90 ... 78 R 6
//   ...
//   end

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "algorithms/problem.hpp"

namespace evo::worker {

/// Ours: the lease an operator worker asks for per task (WorkRequest.lease_seconds): placing
/// the robot, running the gait and typing the outcome takes a person minutes.
inline constexpr double kOperatorLeaseSeconds = 900.0;

/// Paper VII: T_SG = 36.4 s on the robot.
inline constexpr double kPaper7StandardGaitTime = 36.4;

/// One operator-reported outcome.
struct OperatorOutcome {
  double time{0.0};  // s; valid unless fell or missed_gate
  bool fell{false};
  bool missed_gate{false};
};

/// Parses one line of operator input; nullopt with `error` set when it is not a positive
/// finite time below 10000 s, "fell" or "missed" (case-insensitive, surrounding spaces
/// allowed).
std::optional<OperatorOutcome> parse_operator_outcome(std::string_view line, std::string& error);

/// The gait text format of the file comment.
std::string gait_text(const proto::GaitGenome& gait);

/// Where an OperatorProblem talks to its operator.
struct OperatorIo {
  std::istream* in{nullptr};
  std::ostream* out{nullptr};
  std::string gait_out;  // file or device written before each evaluation ("" = none)
  double t_sg{kPaper7StandardGaitTime};
};

/// A problem evaluated by a person; see the file comment.
class OperatorProblem final : public algorithms::Problem {
 public:
  OperatorProblem(std::unique_ptr<const algorithms::Problem> inner, OperatorIo io);
  std::string name() const override { return inner_->name(); }
  proto::GenomeSchema schema() const override { return inner_->schema(); }
  /// @throws InvalidInput if the genome does not fit the schema, std::runtime_error if the
  /// operator's input ends or --gait-out cannot be written.
  algorithms::Evaluation evaluate(const proto::Genome& genome, std::uint64_t seed) const override;

 private:
  std::unique_ptr<const algorithms::Problem> inner_;
  OperatorIo io_;
};

/// A registry with every problem of `inner`, each wrapped in an OperatorProblem using `io`.
/// @pre `inner` outlives the registry.
algorithms::ProblemRegistry operator_registry(const algorithms::ProblemRegistry& inner,
                                              const OperatorIo& io);

}  // namespace evo::worker
