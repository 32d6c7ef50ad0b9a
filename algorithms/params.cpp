#include "algorithms/params.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include <google/protobuf/text_format.h>

#include "algorithms/contracts.hpp"
#include "proto/options.pb.h"

namespace evo::algorithms {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

const proto::ParamSpec& spec_of(const FieldDescriptor& field) {
  return field.options().GetExtension(proto::param);
}

bool is_numeric(const FieldDescriptor& field) {
  switch (field.cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
    case FieldDescriptor::CPPTYPE_INT64:
    case FieldDescriptor::CPPTYPE_UINT32:
    case FieldDescriptor::CPPTYPE_UINT64:
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT:
      return true;
    default:
      return false;
  }
}

double number(const Message& message, const FieldDescriptor& field, int index) {
  const Reflection& r = *message.GetReflection();
  const bool repeated = field.is_repeated();
  switch (field.cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
      return repeated ? r.GetRepeatedInt32(message, &field, index) : r.GetInt32(message, &field);
    case FieldDescriptor::CPPTYPE_INT64:
      return static_cast<double>(repeated ? r.GetRepeatedInt64(message, &field, index)
                                          : r.GetInt64(message, &field));
    case FieldDescriptor::CPPTYPE_UINT32:
      return repeated ? r.GetRepeatedUInt32(message, &field, index) : r.GetUInt32(message, &field);
    case FieldDescriptor::CPPTYPE_UINT64:
      return static_cast<double>(repeated ? r.GetRepeatedUInt64(message, &field, index)
                                          : r.GetUInt64(message, &field));
    case FieldDescriptor::CPPTYPE_FLOAT:
      return repeated ? r.GetRepeatedFloat(message, &field, index) : r.GetFloat(message, &field);
    default:
      return repeated ? r.GetRepeatedDouble(message, &field, index) : r.GetDouble(message, &field);
  }
}

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(15);
  out << value;
  return out.str();
}

// "[1, 100000]", "(0, 86400]", ">= 0", "<= 6"; empty without bounds.
std::string range_of(const proto::ParamSpec& spec) {
  if (spec.has_min() && spec.has_max()) {
    return std::string(spec.min_exclusive() ? "(" : "[") + format_number(spec.min()) + ", " +
           format_number(spec.max()) + "]";
  }
  if (spec.has_min()) return (spec.min_exclusive() ? "> " : ">= ") + format_number(spec.min());
  if (spec.has_max()) return "<= " + format_number(spec.max());
  return "";
}

void check_value(const Message& message, const FieldDescriptor& field, int index,
                 const std::string& name) {
  const proto::ParamSpec& spec = spec_of(field);
  const double value = number(message, field, index);
  const bool below = spec.has_min() && (spec.min_exclusive() ? value <= spec.min() : value < spec.min());
  const bool above = spec.has_max() && value > spec.max();
  if (!std::isfinite(value) || below || above) {
    const std::string range = range_of(spec);
    throw InvalidInput(name + ": " + format_number(value) +
                       (std::isfinite(value) ? " is outside " + range : " is not finite"));
  }
}

std::string type_name(const FieldDescriptor& field) {
  std::string type;
  if (field.cpp_type() == FieldDescriptor::CPPTYPE_ENUM) {
    const auto* e = field.enum_type();
    for (int i = 0; i < e->value_count(); ++i) type += (i ? " | " : "") + e->value(i)->name();
  } else if (field.is_map()) {
    type = "map<string, " + std::string(field.message_type()->map_value()->type_name()) + ">";
  } else {
    type = field.type_name();
  }
  return field.is_repeated() && !field.is_map() ? "repeated " + type : type;
}

// The defaults of message field `field`'s group: its default_value text (this problem's
// defaults for the group) under `outer` (the defaults an enclosing group's text gives it).
std::unique_ptr<Message> group_defaults(const FieldDescriptor& field, const Message* outer) {
  const Message* prototype =
      google::protobuf::MessageFactory::generated_factory()->GetPrototype(field.message_type());
  std::unique_ptr<Message> defaults(prototype->New());
  const std::string& text = spec_of(field).default_value();
  // A default that does not parse is a bug in the declaration, found by the tests.
  if (!text.empty()) EVO_DEMAND(google::protobuf::TextFormat::ParseFromString(text, defaults.get()));
  if (outer != nullptr && outer->GetReflection()->HasField(*outer, &field)) {
    defaults->MergeFrom(outer->GetReflection()->GetMessage(*outer, &field));
  }
  return defaults;
}

void describe(const Descriptor& descriptor, const std::string& prefix, bool markdown,
              const Message* defaults, std::ostringstream& out) {
  for (int i = 0; i < descriptor.field_count(); ++i) {
    const FieldDescriptor& field = *descriptor.field(i);
    const std::string name = prefix + field.name();
    if (field.cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !field.is_map() &&
        !field.is_repeated()) {
      const std::unique_ptr<Message> inner = group_defaults(field, defaults);
      describe(*field.message_type(), name + ".", markdown, inner.get(), out);
      continue;
    }
    const proto::ParamSpec& spec = spec_of(field);
    std::string fallback = spec.required() ? "required" : spec.default_value();
    if (defaults != nullptr && !field.is_repeated() && field.has_presence() &&
        defaults->GetReflection()->HasField(*defaults, &field)) {
      google::protobuf::TextFormat::PrintFieldValueToString(*defaults, &field, -1, &fallback);
    }
    if (fallback.empty() && field.cpp_type() == FieldDescriptor::CPPTYPE_BOOL) fallback = "false";
    if (markdown) {
      std::string type = type_name(field);
      for (std::size_t at = type.find('|'); at != std::string::npos; at = type.find('|', at + 2)) {
        type.replace(at, 1, "\\|");
      }
      out << "| `" << name << "` | " << type << " | " << fallback << " | "
          << range_of(spec) << " | " << spec.unit() << " | " << spec.doc() << " |\n";
    } else {
      out << "  " << name << " (" << type_name(field);
      if (!fallback.empty()) out << (spec.required() ? ", " : ", default ") << fallback;
      if (const std::string range = range_of(spec); !range.empty()) out << ", " << range;
      if (!spec.unit().empty()) out << ", " << spec.unit();
      out << ")\n      " << spec.doc() << "\n";
    }
  }
}

}  // namespace

void complete_params(Message& params, const std::string& path) {
  const Descriptor& descriptor = *params.GetDescriptor();
  const Reflection& reflection = *params.GetReflection();
  for (int i = 0; i < descriptor.field_count(); ++i) {
    const FieldDescriptor& field = *descriptor.field(i);
    const proto::ParamSpec& spec = spec_of(field);
    const std::string name = path + "." + field.name();
    if (field.is_repeated()) {
      const int size = reflection.FieldSize(params, &field);
      if (size == 0 && spec.required()) throw InvalidInput(name + ": required");
      if (is_numeric(field)) {
        for (int k = 0; k < size; ++k) check_value(params, field, k, name + "[" + std::to_string(k) + "]");
      }
      continue;
    }
    const bool present = !field.has_presence() || reflection.HasField(params, &field);
    if (field.cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (!reflection.HasField(params, &field) && spec.required()) {
        throw InvalidInput(name + ": required");
      }
      // A group is always filled in: the job's fields, then this problem's defaults for the
      // group (the field's default_value), then the group's own.
      Message& group = *reflection.MutableMessage(&params, &field);
      if (!spec.default_value().empty()) {
        const std::unique_ptr<Message> filled = group_defaults(field, nullptr);
        const Reflection& inner = *group.GetReflection();
        for (int k = 0; k < field.message_type()->field_count(); ++k) {
          const FieldDescriptor* member = field.message_type()->field(k);
          if (member->is_repeated() && inner.FieldSize(group, member) > 0) {
            filled->GetReflection()->ClearField(filled.get(), member);
          }
        }
        filled->MergeFrom(group);
        group.CopyFrom(*filled);
      }
      complete_params(group, name);
      continue;
    }
    if (field.has_presence() && !reflection.HasField(params, &field)) {
      if (spec.required()) throw InvalidInput(name + ": required");
      if (spec.default_value().empty()) continue;
      // A default that does not parse is a bug in the declaration, found by the tests.
      EVO_DEMAND(google::protobuf::TextFormat::ParseFieldValueFromString(spec.default_value(),
                                                                         &field, &params));
    } else if (!present) {
      continue;
    }
    if (is_numeric(field)) check_value(params, field, -1, name);
  }
}

std::string describe_params(const Descriptor& descriptor, bool markdown) {
  std::ostringstream out;
  if (markdown) {
    out << "| parameter | type | default | range | unit | meaning |\n|---|---|---|---|---|---|\n";
  }
  describe(descriptor, "", markdown, nullptr, out);
  return out.str();
}

std::string params_summary(const Descriptor& descriptor) {
  return descriptor.options().GetExtension(proto::problem_params).summary();
}

std::string params_genome(const Descriptor& descriptor) {
  return descriptor.options().GetExtension(proto::problem_params).genome();
}

std::string params_problem(const Descriptor& descriptor) {
  return descriptor.options().GetExtension(proto::problem_params).problem();
}

}  // namespace evo::algorithms

namespace evo::algorithms {
namespace {

// The path of the parameter that `name` was (formerly) or, with `by_formerly` false, is
// called, searching nested groups too; empty if none.
std::string search_param(const Descriptor& descriptor, const std::string& name, bool by_formerly) {
  for (int i = 0; i < descriptor.field_count(); ++i) {
    const FieldDescriptor& field = *descriptor.field(i);
    const auto& formerly = spec_of(field).formerly();
    if (by_formerly ? std::find(formerly.begin(), formerly.end(), name) != formerly.end()
                    : field.name() == name) {
      return field.name();
    }
    if (field.cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !field.is_map() &&
        !field.is_repeated()) {
      const std::string inner = search_param(*field.message_type(), name, by_formerly);
      if (!inner.empty()) return field.name() + "." + inner;
    }
  }
  return "";
}

}  // namespace

std::string find_param(const Descriptor& descriptor, const std::string& name) {
  const std::string renamed = search_param(descriptor, name, true);
  return renamed.empty() ? search_param(descriptor, name, false) : renamed;
}

}  // namespace evo::algorithms
