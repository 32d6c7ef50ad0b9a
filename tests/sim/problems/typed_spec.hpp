#pragma once
// A ProblemSpec for problem `name` with its typed parameters written as a job file writes
// them: typed_spec("lgp.biped26", "stop { max_time: 2 }") is
// `name: "lgp.biped26" lgp_biped26 { stop { max_time: 2 } }`.

#include <string>

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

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
