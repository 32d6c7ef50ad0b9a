#pragma once
// JSON for what the commands print on stdout (`evo status`, `evo monitor --jsonl`, the result
// of `evo run --json`): numbers as JSON numbers, 64-bit counters included.
//
// protobuf's own JSON printer writes int64 and uint64 fields as strings (the proto3 JSON
// mapping does, for JavaScript's sake); a researcher's script reading `evaluations` expects
// a number, so these commands print messages with message_json instead.

#include <string>
#include <string_view>

#include <google/protobuf/message.h>

namespace evo::transport {

/// `text` as a JSON string literal, quotes included. Control characters are escaped; bytes
/// that are not UTF-8 pass through unchanged (every string evo prints is UTF-8 checked by
/// the protobuf parser or is a path).
std::string json_string(std::string_view text);

/// A number as JSON: the shortest text that reads back as the same double; NaN and the
/// infinities as null (JSON has neither).
std::string json_number(double value);

/// `message` as one line of JSON: every field, set or not, under its .proto name (nested
/// messages only when set); integers and doubles as numbers, enums by name, bools as
/// true/false, repeated fields as arrays, map fields as objects, bytes as hex strings.
std::string message_json(const google::protobuf::Message& message);

}  // namespace evo::transport
