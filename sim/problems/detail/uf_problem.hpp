#pragma once
// The Problem shared by uf.guard (Paper IV) and uf.apartment (Paper V): a UTILITY genome's
// polynomials drive the wheeled robot through one episode (uf_episode.hpp); fitness is the
// time in B1 beyond the 1-second threshold of each stay.
//
// Genomes come from the network: a genome of the wrong kind, with the wrong number of
// polynomials or exponents throws InvalidInput (the worker reports a failed task); a genome
// with a NaN or infinite coefficient scores 0 with a logged warning (no simulation).
//
// Arena files: the `arena` option names one; a relative name that does not exist as given
// is looked up in the data directories, in order: $EVO_DATA_DIR, <executable>/../share/evo,
// <executable>/../examples, <executable>/../../examples (a build tree) and the source tree's
// examples/ (compile definition EVO_SOURCE_DATA_DIR). The default is uf/arenas/<task>.arena.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "algorithms/problem.hpp"
#include "sim/problems/detail/uf_episode.hpp"

namespace evo::sim::detail {

/// A UF robot problem; immutable once built, evaluate() is thread-safe.
class UfRobotProblem final : public algorithms::Problem {
 public:
  UfRobotProblem(std::string name, UfEpisodeModel model, std::uint32_t degree,
                 double coefficient_range);

  std::string name() const override { return name_; }
  /// No noise (Papers IV and V); dWorldStep draws nothing from dRand.
  bool seed_independent() const override { return true; }
  proto::GenomeSchema schema() const override;
  algorithms::Evaluation evaluate(const proto::Genome& genome,
                                  std::uint64_t seed) const override;
  /// Writes <stem>.csv, <stem>.svg and <stem>.json (see Problem::write_replay).
  bool write_replay(const proto::Genome& genome, std::uint64_t seed,
                    const std::filesystem::path& out_dir, const std::string& stem) const override;

  /// Runs `genome` and records every step into `trajectory` (for replay and pictures).
  algorithms::Evaluation evaluate_recorded(const proto::Genome& genome, std::uint64_t seed,
                                           Trajectory& trajectory) const;
  const UfEpisodeModel& model() const { return model_; }

 private:
  algorithms::Evaluation run(const proto::Genome& genome, std::uint64_t seed,
                             Trajectory* trajectory) const;

  std::string name_;
  UfEpisodeModel model_;
  std::uint32_t degree_{3};
  double coefficient_range_{1.0};
};

/// Finds an arena file (see the file comment). @throws InvalidInput listing where it looked.
std::string find_arena_file(const std::string& name);

/// The episode model of a UF robot problem from the parameters every one has (`path` names
/// its parameter message in errors: "problem.uf_guard"); the arena file is loaded here.
/// @throws InvalidInput if max_time is below time_step or the arena cannot be read.
UfEpisodeModel uf_episode_model(UfTask task, bool charge_anywhere, double time_step,
                                double max_time, double initial_energy, const std::string& arena,
                                const std::string& path);

}  // namespace evo::sim::detail
