#pragma once
// Problem: a fitness function over genomes, found by name in a ProblemRegistry.
//
// Models: genome -> simulated (or computed) behaviour -> fitness, always maximised.
// Required: name(), schema() (what a genome of this problem looks like, so the coordinator
// can build populations without knowing the problem), evaluate().
// Optional: write_replay() (default: nothing to replay), used by `evo replay` and after a run;
// seed_independent() (default false): true lets a job reuse a result for an identical genome
// (dispatch.reuse_identical); canonical() (default: none) widens "identical" to genomes that
// must evaluate alike (LGP: the same effective programs).
// Thread-safety: evaluate() is const and must be safe to call from several threads at once;
// all mutable state of one evaluation lives inside that call.
// Determinism: evaluate(genome, seed) gives the same Evaluation on one build.
//
// The concept is a virtual interface held by unique_ptr<const Problem> rather than a pagmo
// value wrapper: problems are built once per job from a ProblemSpec and never copied.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "proto/evo.pb.h"

namespace evo::algorithms {

/// The outcome of one evaluation: a fitness (maximised) plus named measures.
struct Evaluation {
  double fitness{0.0};
  std::map<std::string, double> measures;  // distance, speed, falls, energy, steps, ...
};

/// A fitness function over genomes. See the file comment for the contract.
class Problem {
 public:
  // Not copyable: held by unique_ptr<const Problem>, shared read-only by evaluator threads.
  Problem() = default;
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;
  virtual ~Problem() = default;

  /// The registered name, e.g. "bench.sinc".
  virtual std::string name() const = 0;
  /// What a genome of this problem looks like (kind, per-gene bounds).
  virtual proto::GenomeSchema schema() const = 0;
  /// Evaluates one genome. Throws InvalidInput if the genome does not fit schema().
  virtual Evaluation evaluate(const proto::Genome& genome, std::uint64_t seed) const = 0;
  /// Re-simulates `genome` with recording and writes <stem>.csv (trajectory), <stem>.svg
  /// (picture) and <stem>.json (fitness and measures) into `out_dir`; false if this problem
  /// has nothing to replay. @throws InvalidInput as evaluate(), std::runtime_error naming a
  /// file that cannot be written.
  virtual bool write_replay(const proto::Genome& /*genome*/, std::uint64_t /*seed*/,
                            const std::filesystem::path& /*out_dir*/,
                            const std::string& /*stem*/) const {
    return false;
  }
  /// Named groups of gene indices (e.g. the genes of one joint's CPG), so job files can pick
  /// genes by name (initial_population.randomise); default: none.
  virtual std::map<std::string, std::vector<std::uint32_t>> gene_groups() const { return {}; }
  /// True if evaluate() ignores its seed: one genome always gets the same Evaluation (on one
  /// build; measured timings aside), so a result may stand for every later evaluation of an
  /// identical genome. Problems with evaluation noise drawn from the seed return false.
  virtual bool seed_independent() const { return false; }
  /// Writes into `out` a genome that every genome evaluating as `genome` does maps to, with
  /// what cannot change the evaluation left out (LGP: each program's effective instructions),
  /// and returns true; the default writes nothing and returns false (the genome is its own).
  /// dispatch.reuse_identical keys results by it. It need not be a valid genome itself.
  /// @throws InvalidInput as evaluate() for a genome that does not fit schema().
  virtual bool canonical(const proto::Genome& /*genome*/, proto::Genome& /*out*/) const { return false; }
};

/// Name -> factory for every problem a process knows. Factories validate the ProblemSpec and
/// throw InvalidInput naming the bad parameter.
class ProblemRegistry {
 public:
  using Factory = std::function<std::unique_ptr<const Problem>(const proto::ProblemSpec&)>;

  /// Registers `factory` under `name`. @pre the name is not registered yet.
  void add(const std::string& name, std::string summary, Factory factory);
  /// Builds the problem `spec.name()`. @throws InvalidInput for an unknown name or bad params.
  std::unique_ptr<const Problem> make(const proto::ProblemSpec& spec) const;
  bool contains(const std::string& name) const { return entries_.count(name) > 0; }
  /// Registered names with their one-line summaries, sorted by name.
  std::vector<std::pair<std::string, std::string>> list() const;

 private:
  struct Entry {
    std::string summary;
    Factory factory;
  };
  std::map<std::string, Entry> entries_;
};

/// Reads a numeric parameter with a default; throws InvalidInput naming the parameter when the
/// value lies outside [lo, hi].
double param_or(const proto::ProblemSpec& spec, const std::string& key, double fallback,
                double lo, double hi);

/// Throws InvalidInput if `spec` sets a parameter or option whose name is not in `known`
/// (catches typos in job files).
void reject_unknown_params(const proto::ProblemSpec& spec, const std::vector<std::string>& known);

}  // namespace evo::algorithms
