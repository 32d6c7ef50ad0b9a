#pragma once
// summary.json, the file a coordinator leaves in its run folder when its job ends: the
// RunSummary message (proto/summary.proto) and its text, printed by protobuf's JSON printer.

#include <cstdint>
#include <string>

#include "proto/evo.pb.h"
#include "proto/summary.pb.h"

namespace evo::coordinator {

/// Sets `value` to `number`, or to null when `number` is NaN or infinite (JSON has neither).
void set_number_or_null(google::protobuf::Value* value, double number);

/// A worker name as summary.json shows it. Names come from the network: any character but
/// [A-Za-z0-9._-] is written as '_'.
std::string summary_worker_name(const std::string& name);

/// Adds `applied` results to worker `name`'s count in `summary.applied_by_worker` (under
/// summary_worker_name; names that read the same there share one count).
void add_applied_by_worker(proto::RunSummary& summary, const std::string& name,
                           std::uint64_t applied);

/// Appends `stats` (already in the job's sense of fitness) to `summary.demes`.
void add_deme(proto::RunSummary& summary, const proto::DemeStats& stats);

/// The text of summary.json: one key per line (nested objects and arrays indented under
/// theirs), snake_case keys in field-number order, worker names sorted, a final newline.
std::string summary_json(const proto::RunSummary& summary);

}  // namespace evo::coordinator
