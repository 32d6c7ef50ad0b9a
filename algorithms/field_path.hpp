#pragma once
// Fields of a protobuf message by dotted path, as `evo run --set`, experiment sets and
// parameter grids write them:
//   demes.size = 20
//   demes.variation.utility.method = M5          (enum values by name)
//   problem.lgp_biped26.stop.max_time = 4        (typed problem parameters)
//   problem.params.p = 3                         (map entries by key; the map's path alone
//                                                 replaces the whole map: [{key: "p" value: 3}])
//   problem.lgp_biped26.model = lgp-bipeds/models/biped26_child.model   (strings need no quotes)
// The value is written in protobuf text format for the field's type, so whatever a job file
// accepts for that field is accepted here; a message field takes its fields' text
// ("{ max_time: 4 }" or "max_time: 4"), a repeated field is replaced ("[1, 2]").

#include <string>

#include <google/protobuf/message.h>

namespace evo::algorithms {

/// Sets the field at `path` of `root` to `value`, replacing what it held and creating
/// enclosing messages as needed. @throws InvalidInput "PATH: ..." naming the unknown field
/// (and the fields the message has), or a value that does not parse for the field's type;
/// `root` is unchanged when it throws.
void set_field(google::protobuf::Message& root, const std::string& path, const std::string& value);

/// Clears the field at `path` of `root` (it reads as unset again). @throws InvalidInput as
/// set_field for an unknown field.
void clear_field(google::protobuf::Message& root, const std::string& path);

}  // namespace evo::algorithms
