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

namespace evo::sim {

namespace typed_detail {

// The message of `spec`'s typed parameters at `path` ("joints" in "joints.held") and the
// field the path's last part names.
inline std::pair<google::protobuf::Message*, const google::protobuf::FieldDescriptor*> locate(
    proto::ProblemSpec& spec, const std::string& path) {
  std::string field = spec.name();
  for (char& c : field) c = c == '.' ? '_' : c;
  google::protobuf::Message* message = &spec;
  std::string rest = field + "." + path;
  while (true) {
    const std::size_t dot = rest.find('.');
    const std::string part = rest.substr(0, dot);
    const auto* descriptor = message->GetDescriptor()->FindFieldByName(part);
    EXPECT_NE(descriptor, nullptr) << part << " in " << path;
    if (descriptor == nullptr) return {nullptr, nullptr};
    if (dot == std::string::npos) return {message, descriptor};
    message = message->GetReflection()->MutableMessage(message, descriptor);
    rest = rest.substr(dot + 1);
  }
}

}  // namespace typed_detail

/// Sets the typed parameter at `path` (relative to the problem's message, "joints.held") to
/// `value` in text format ("[\"left_hip3\"]", "TWO_POINT", "{}"), replacing what it held, as
/// `--set` does.
inline void set_param(proto::ProblemSpec& spec, const std::string& path, const std::string& value) {
  const auto [message, field] = typed_detail::locate(spec, path);
  if (field == nullptr) return;
  message->GetReflection()->ClearField(message, field);
  const std::string text = field->name() + ": " + value;
  EXPECT_TRUE(google::protobuf::TextFormat::MergeFromString(text, message)) << text;
}

/// Sets the numeric (or boolean) typed parameter at `path` to `value`.
inline void set_param(proto::ProblemSpec& spec, const std::string& path, double value) {
  const auto [message, field] = typed_detail::locate(spec, path);
  if (field == nullptr) return;
  const auto* r = message->GetReflection();
  switch (field->cpp_type()) {
    case google::protobuf::FieldDescriptor::CPPTYPE_INT32:
      r->SetInt32(message, field, static_cast<std::int32_t>(value));
      break;
    case google::protobuf::FieldDescriptor::CPPTYPE_BOOL:
      r->SetBool(message, field, value != 0.0);
      break;
    default:
      r->SetDouble(message, field, value);
  }
}

/// Clears the typed parameter at `path`: it takes its default again.
inline void clear_param(proto::ProblemSpec& spec, const std::string& path) {
  const auto [message, field] = typed_detail::locate(spec, path);
  if (field != nullptr) message->GetReflection()->ClearField(message, field);
}

}  // namespace evo::sim
