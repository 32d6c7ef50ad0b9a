#pragma once
// Objective: the sense of a job's fitness (ProblemSpec.minimize). The engines always maximise;
// a minimised problem's values are negated where results come in and negated back wherever
// the coordinator shows them (stats, best, status, summary, migrations), so users only ever
// see the problem's own values. Negation is exact, and a maximised job's values pass through
// untouched.

#include <limits>
#include <vector>

#include "proto/evo.pb.h"

namespace evo::coordinator {

class Objective {
 public:
  explicit Objective(bool minimize) : minimize_(minimize) {}
  explicit Objective(const proto::JobSpec& spec) : Objective(spec.problem().minimize()) {}

  bool minimize() const { return minimize_; }
  /// A problem's value as the engines see it (larger is better).
  double internal(double value) const { return minimize_ ? -value : value; }
  /// An engine's value as the problem gives it (internal() undone).
  double user(double internal_value) const { return minimize_ ? -internal_value : internal_value; }
  /// The value shown for "nothing yet" (the worst possible): -inf maximising, +inf minimising.
  double worst() const { return user(-std::numeric_limits<double>::infinity()); }
  /// True if the user value `a` is better than `b`.
  bool better(double a, double b) const { return minimize_ ? a < b : a > b; }
  /// A deme's statistics in the problem's own values (best and mean; spreads are unchanged).
  proto::DemeStats user(proto::DemeStats stats) const {
    stats.set_best(user(stats.best()));
    stats.set_mean(user(stats.mean()));
    return stats;
  }
  std::vector<proto::DemeStats> user(std::vector<proto::DemeStats> stats) const {
    for (auto& deme : stats) deme = user(std::move(deme));
    return stats;
  }

 private:
  bool minimize_;
};

}  // namespace evo::coordinator
