#include "algorithms/field_path.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <memory>
#include <sstream>
#include <vector>

#include "algorithms/contracts.hpp"

namespace evo::algorithms {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// Keeps the parser's first complaint for the error message.
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int, google::protobuf::io::ColumnNumber, const std::string& message) override {
    if (text.empty()) text = message;
  }
  std::string text;
};

std::string quoted(const std::string& value) {
  if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') &&
      value.back() == value.front()) {
    return value;
  }
  std::string out = "\"";
  for (const char c : value) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string field_names(const google::protobuf::Descriptor& message) {
  std::string names;
  for (int i = 0; i < message.field_count(); ++i) {
    names += (i == 0 ? "" : ", ") + message.field(i)->name();
  }
  return names;
}

// Replaces `field` of `message` by `value` written in text format.
void assign(Message& message, const FieldDescriptor& field, const std::string& value,
            const std::string& path) {
  std::string text = field.name();
  if (field.cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !field.is_repeated()) {
    const bool braced = value.find_first_not_of(" \t") != std::string::npos &&
                        value[value.find_first_not_of(" \t")] == '{';
    text += braced ? " " + value : " { " + value + " }";
  } else if (field.cpp_type() == FieldDescriptor::CPPTYPE_STRING && !field.is_repeated()) {
    text += ": " + quoted(value);
  } else {
    text += ": " + value;
  }
  std::unique_ptr<Message> scratch(message.New());
  scratch->CopyFrom(message);
  scratch->GetReflection()->ClearField(scratch.get(), &field);
  google::protobuf::TextFormat::Parser parser;
  FirstError error;
  parser.RecordErrorsTo(&error);
  if (!parser.MergeFromString(text, scratch.get())) {
    throw InvalidInput(path + ": '" + value + "' is not a valid " + field.type_name() + " (" +
                       error.text + ")");
  }
  message.CopyFrom(*scratch);
}

void assign_map_entry(Message& message, const FieldDescriptor& field, const std::string& key,
                      const std::string& value, const std::string& path) {
  const Reflection& reflection = *message.GetReflection();
  const FieldDescriptor& key_field = *field.message_type()->map_key();
  const FieldDescriptor& value_field = *field.message_type()->map_value();
  // Build the new entry first, so a bad value leaves the map as it was.
  std::unique_ptr<Message> fresh(
      google::protobuf::MessageFactory::generated_factory()->GetPrototype(field.message_type())->New());
  assign(*fresh, key_field, key, path);
  assign(*fresh, value_field, value, path);
  std::string fresh_key;
  google::protobuf::TextFormat::PrintFieldValueToString(*fresh, &key_field, -1, &fresh_key);
  for (int i = reflection.FieldSize(message, &field) - 1; i >= 0; --i) {
    const Message& existing = reflection.GetRepeatedMessage(message, &field, i);
    std::string existing_key;
    google::protobuf::TextFormat::PrintFieldValueToString(existing, &key_field, -1, &existing_key);
    if (existing_key == fresh_key) {
      reflection.SwapElements(&message, &field, i, reflection.FieldSize(message, &field) - 1);
      reflection.RemoveLast(&message, &field);
    }
  }
  reflection.AddMessage(&message, &field)->CopyFrom(*fresh);
}


// The path's segments. @throws InvalidInput for an empty path or segment.
std::vector<std::string> segments_of(const std::string& path) {
  std::vector<std::string> segments;
  std::istringstream parts(path);
  for (std::string segment; std::getline(parts, segment, '.');) segments.push_back(segment);
  if (segments.empty() || path.back() == '.') {
    throw InvalidInput(path + ": not a field path (e.g. demes.size)");
  }
  for (const std::string& segment : segments) {
    if (segment.empty()) throw InvalidInput(path + ": not a field path (e.g. demes.size)");
  }
  return segments;
}

// The message holding the field segments[i] names and that field, walking (and creating)
// the enclosing messages; `i` is left at the field's segment.
std::pair<Message*, const FieldDescriptor*> locate(Message& root, const std::vector<std::string>& segments,
                                                   std::size_t& i, const std::string& path) {
  Message* message = &root;
  for (i = 0;; ++i) {
    const google::protobuf::Descriptor& type = *message->GetDescriptor();
    const FieldDescriptor* field = type.FindFieldByName(segments[i]);
    if (field == nullptr) {
      throw InvalidInput(path + ": " + type.name() + " has no field '" + segments[i] +
                         "' (fields: " + field_names(type) + ")");
    }
    if (field->is_map() || i + 1 == segments.size()) return {message, field};
    if (field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE || field->is_repeated()) {
      throw InvalidInput(path + ": " + segments[i] + " is not a message field, so it has no '" +
                         segments[i + 1] + "'");
    }
    message = message->GetReflection()->MutableMessage(message, field);
  }
}

}  // namespace

void set_field(Message& root, const std::string& path, const std::string& value) {
  const std::vector<std::string> segments = segments_of(path);
  std::unique_ptr<Message> copy(root.New());
  copy->CopyFrom(root);
  std::size_t i = 0;
  const auto [message, field] = locate(*copy, segments, i, path);
  if (field->is_map() && i + 1 < segments.size()) {
    if (i + 2 != segments.size()) {
      throw InvalidInput(path + ": " + segments[i] + " is a map: write " + segments[i] + ".KEY with one key");
    }
    assign_map_entry(*message, *field, segments[i + 1], value, path);
  } else {
    assign(*message, *field, value, path);
  }
  root.CopyFrom(*copy);
}

void clear_field(Message& root, const std::string& path) {
  const std::vector<std::string> segments = segments_of(path);
  std::size_t i = 0;
  const auto [message, field] = locate(root, segments, i, path);
  message->GetReflection()->ClearField(message, field);
}

}  // namespace evo::algorithms
