#pragma once
// Typed problem parameters: a problem's parameters are one protobuf message whose fields
// carry their meaning, unit, default and bounds as custom options (proto/options.proto).
// These functions read those options from the descriptor, so validation, defaults and the
// help that `evo problems NAME` and docs/problems.md print come from one declaration.

#include <string>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

namespace evo::algorithms {

/// Fills every unset parameter of `params` that has a default with it and checks every
/// parameter against its bounds. Message fields (groups of parameters such as a robot's
/// physics) are always filled in: the job's values first, then the defaults the field's
/// default_value text gives, then the group's own. `path` names the message
/// in errors ("problem.bench_rastrigin"). @throws InvalidInput "PATH.FIELD: VALUE is outside
/// [MIN, MAX]", "PATH.FIELD: required", or "PATH.FIELD: VALUE is not a whole number".
void complete_params(google::protobuf::Message& params, const std::string& path);

/// The path ("physics.iterations") of the parameter of `descriptor` that an untyped job
/// file's `params`/`options` key `name` stands for: the field that lists it in `formerly`,
/// else a field of that name, nested groups searched too; empty if none.
std::string find_param(const google::protobuf::Descriptor& descriptor, const std::string& name);

/// The parameters of `descriptor`, one per line (markdown: a table row each), with type,
/// default, range, unit and meaning; nested messages' fields are named "outer.inner".
std::string describe_params(const google::protobuf::Descriptor& descriptor, bool markdown);

/// The one-line summary and the genome sentence of a parameter message (its problem_params
/// option); empty if it has none.
std::string params_summary(const google::protobuf::Descriptor& descriptor);
std::string params_genome(const google::protobuf::Descriptor& descriptor);
/// The problem name its problem_params option declares (empty if none).
std::string params_problem(const google::protobuf::Descriptor& descriptor);

}  // namespace evo::algorithms
