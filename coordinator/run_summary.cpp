#include "coordinator/run_summary.hpp"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/type_resolver.h>
#include <google/protobuf/util/type_resolver_util.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <cmath>
#include <memory>

namespace evo::coordinator {

namespace {
constexpr const char* kTypeUrlPrefix = "type.googleapis.com";
}  // namespace

void set_number_or_null(google::protobuf::Value* value, double number) {
  if (std::isfinite(number)) {
    value->set_number_value(number);
  } else {
    value->set_null_value(google::protobuf::NULL_VALUE);
  }
}

std::string summary_worker_name(const std::string& name) {
  std::string safe = name;
  for (char& c : safe) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  }
  return safe;
}

void add_applied_by_worker(proto::RunSummary& summary, const std::string& name,
                           std::uint64_t applied) {
  google::protobuf::Value& count =
      (*summary.mutable_applied_by_worker()->mutable_fields())[summary_worker_name(name)];
  count.set_number_value(count.number_value() + static_cast<double>(applied));
}

void add_deme(proto::RunSummary& summary, const proto::DemeStats& stats) {
  proto::DemeSummary& deme = *summary.add_demes();
  deme.set_deme(stats.deme());
  deme.set_evaluations(static_cast<double>(stats.evaluations()));
  set_number_or_null(deme.mutable_best(), stats.best());
  set_number_or_null(deme.mutable_mean(), stats.mean());
  deme.set_barrier_waits(static_cast<double>(stats.barrier_waits()));
  deme.set_migrations_in(static_cast<double>(stats.migrations_in()));
}

// MessageToJsonString serialises the message with map entries in hash order; serialising it
// deterministically first (map entries sorted by key) and printing that with the same
// printer lists the workers by name, so two identical runs write identical files.
std::string summary_json(const proto::RunSummary& summary) {
  std::string binary;
  {
    google::protobuf::io::StringOutputStream stream(&binary);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    summary.SerializeToCodedStream(&coded);
  }
  static const std::unique_ptr<google::protobuf::util::TypeResolver> resolver(
      google::protobuf::util::NewTypeResolverForDescriptorPool(
          kTypeUrlPrefix, google::protobuf::DescriptorPool::generated_pool()));
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  std::string json;
  const auto status = google::protobuf::util::BinaryToJsonString(
      resolver.get(), std::string(kTypeUrlPrefix) + "/" + summary.GetDescriptor()->full_name(),
      binary, &json, options);
  if (!status.ok()) {
    // Not expected: every string in the summary is the coordinator's own or sanitised.
    spdlog::error("summary.json: the JSON printer failed: {}", status.ToString());
    return "{}\n";
  }
  if (json.empty() || json.back() != '\n') json += '\n';
  return json;
}

}  // namespace evo::coordinator
