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
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "proto/evo.pb.h"

namespace evo::algorithms {

/// The outcome of one evaluation: a fitness (maximised) plus named measures.
struct Evaluation {
  double fitness{0.0};
  std::map<std::string, double> measures;  // distance, speed, falls, energy, steps, ...
};

/// One genome of a batch (Problem::evaluate_batch).
struct BatchItem {
  const proto::Genome* genome{nullptr};
  std::uint64_t seed{0};
};

/// The outcome of one genome of a batch: its Evaluation, or the text of why it failed.
struct BatchOutcome {
  std::optional<Evaluation> evaluation;
  std::string error;       // set when evaluation is empty
  double seconds{-1.0};    // the evaluation's own cost when the problem measured it; < 0: not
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
  /// How many genomes this problem would rather evaluate at once (evaluate_batch); 1, the
  /// default, means one at a time. Problems that pipeline work to another process say more.
  virtual std::size_t preferred_batch() const { return 1; }
  /// Evaluates `items` (at most preferred_batch() of them), one outcome each, in order. The
  /// default calls evaluate() for each and turns an exception into that item's error; it
  /// never throws. Overrides must not throw either: a failure is an item's error.
  virtual std::vector<BatchOutcome> evaluate_batch(std::span<const BatchItem> items) const;
};

/// Name -> factory for every problem a process knows. Factories validate the ProblemSpec and
/// throw InvalidInput naming the bad parameter.
class ProblemRegistry {
 public:
  using Factory = std::function<std::unique_ptr<const Problem>(const proto::ProblemSpec&)>;

  /// The factory of a problem with typed parameters: the job's parameter message, every
  /// default filled in and every bound checked (algorithms/params.hpp), and the whole spec.
  using TypedFactory = std::function<std::unique_ptr<const Problem>(
      const google::protobuf::Message& params, const proto::ProblemSpec& spec)>;

  /// Registers a problem whose parameters are the message `Params`, named, summarised and
  /// documented by its options (proto/options.proto: problem_params, and param on each
  /// field). Built-in problems' messages are fields of ProblemSpec; a plugin's travels in
  /// ProblemSpec.config (an Any). `evo problems NAME` prints the parameters from it.
  /// @throws InvalidInput if the message declares no problem name or the name is taken.
  template <class Params>
  void add(std::function<std::unique_ptr<const Problem>(const Params&, const proto::ProblemSpec&)>
               factory) {
    add_typed(*Params::descriptor(),
              [factory](const google::protobuf::Message& params, const proto::ProblemSpec& spec) {
                return factory(static_cast<const Params&>(params), spec);
              });
  }
  void add_typed(const google::protobuf::Descriptor& params, TypedFactory factory);
  /// The parameter message of `name`, or nullptr for a problem without typed parameters.
  const google::protobuf::Descriptor* params_descriptor(const std::string& name) const;

  /// Registers `factory` under `name` with a one-line `summary` and an optional `help`: what
  /// a job file must say for this problem (its genome, parameters, defaults and bounds), as
  /// `evo problems NAME` prints it. @throws InvalidInput if the name is empty or taken.
  void add(const std::string& name, std::string summary, Factory factory, std::string help = {});
  /// Builds the problem `spec.name()`. @throws InvalidInput for an unknown name or bad params.
  std::unique_ptr<const Problem> make(const proto::ProblemSpec& spec) const;
  bool contains(const std::string& name) const { return entries_.count(name) > 0; }
  /// Registered names with their one-line summaries, sorted by name.
  std::vector<std::pair<std::string, std::string>> list() const;
  /// The help text of `name` (empty if none or unknown).
  std::string help(const std::string& name) const;
  /// Where `name` comes from: the plugin that registered it ("libmine.so (my_plugin, evo
  /// 0.1.0)"), empty for a built-in or unknown problem.
  std::string origin(const std::string& name) const;
  /// Adds every problem of `other`, recording `origin` for each. All or nothing.
  /// @throws InvalidInput naming the problem and both origins if a name is already taken.
  void merge(const ProblemRegistry& other, const std::string& origin);

 private:
  struct Entry {
    std::string summary;
    Factory factory;
    std::string help;
    std::string origin;
    const google::protobuf::Descriptor* params{nullptr};  // typed problems only
  };
  std::map<std::string, Entry> entries_;
};

/// The ProblemSpec field that holds a built-in problem's parameter message `params`
/// (e.g. bench_rastrigin for BenchRastriginParams), or nullptr: a plugin's, held in `config`.
const google::protobuf::FieldDescriptor* problem_spec_field(
    const google::protobuf::Descriptor& params);

/// The typed parameters of `spec` for a problem whose parameter message is `params`: a copy
/// of the ProblemSpec field of that type (built-in problems) or of `config` (plugins), or an
/// empty message, with every default filled in and every bound checked. A legacy
/// params/options entry, or another problem's parameter message, is an error naming the field
/// to write instead. @throws InvalidInput.
std::unique_ptr<google::protobuf::Message> typed_params(const proto::ProblemSpec& spec,
                                                        const google::protobuf::Descriptor& params);

}  // namespace evo::algorithms
