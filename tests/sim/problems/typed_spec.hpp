#pragma once
// A ProblemSpec for problem `name` with its typed parameters written as a job file writes
// them: typed_spec("lgp.biped26", "stop { max_time: 2 }") is
// `name: "lgp.biped26" lgp_biped26 { stop { max_time: 2 } }`.

#include <sstream>
#include <string>

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include "algorithms/field_path.hpp"
#include "proto/evo.pb.h"

namespace evo::sim {

inline proto::ProblemSpec typed_spec(const std::string& name, const std::string& params = "") {
  std::string field = name;
  for (char& c : field) c = c == '.' ? '_' : c;
  proto::ProblemSpec spec;
  const std::string text = "name: \"" + name + "\" " + field + " { " + params + " }";
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &spec)) << text;
  return spec;
}

/// Merges more typed parameters (text, as above) into `spec`'s.
inline void add_params(proto::ProblemSpec& spec, const std::string& params) {
  std::string field = spec.name();
  for (char& c : field) c = c == '.' ? '_' : c;
  proto::ProblemSpec more;
  const std::string text = field + " { " + params + " }";
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &more)) << text;
  spec.MergeFrom(more);
}

}  // namespace evo::sim

namespace evo::sim {

namespace typed_detail {

// The path of the typed parameter `path` of `spec`'s problem ("lgp_biped26.joints.held").
inline std::string field_path(const proto::ProblemSpec& spec, const std::string& path) {
  std::string field = spec.name();
  for (char& c : field) c = c == '.' ? '_' : c;
  return field + "." + path;
}

}  // namespace typed_detail

/// Sets the typed parameter at `path` (relative to the problem's message, "joints.held") to
/// `value` in text format ("[\"left_hip3\"]", "TWO_POINT"), replacing what it held, as
/// `--set` does (algorithms::set_field).
inline void set_param(proto::ProblemSpec& spec, const std::string& path, const std::string& value) {
  try {
    algorithms::set_field(spec, typed_detail::field_path(spec, path), value);
  } catch (const std::exception& error) {
    ADD_FAILURE() << error.what();
  }
}

/// Sets the numeric typed parameter at `path` to `value` (a boolean one takes 0 or 1).
inline void set_param(proto::ProblemSpec& spec, const std::string& path, double value) {
  std::ostringstream text;
  text.precision(17);
  text << value;
  set_param(spec, path, text.str());
}

/// Clears the typed parameter at `path`: it takes its default again.
inline void clear_param(proto::ProblemSpec& spec, const std::string& path) {
  try {
    algorithms::clear_field(spec, typed_detail::field_path(spec, path));
  } catch (const std::exception& error) {
    ADD_FAILURE() << error.what();
  }
}

}  // namespace evo::sim
