// Fuzz target: every protobuf message a coordinator, worker or monitor takes from the network,
// through the same handling they get there. Byte 0 picks the message, the rest is its body:
//   EvalTask       -> its genome validated against each built-in problem's schema, and
//                     evaluated by the cheap problems (bench.*, uf.toy) when valid
//   JobAnnouncement-> validate_job (what a worker does before serving a foreign job)
//   EvalResult, WorkRequest, WorkerStatus, StatsSample, MigrationEvent, BestIndividual,
//   JobStatus      -> decoded and printed as JSON as evo monitor --jsonl and evo status print them
// Nothing may crash, hang or leak; InvalidInput is the expected answer to bad data.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "algorithms/representation.hpp"
#include "coordinator/job_file.hpp"
#include "proto/evo.pb.h"
#include "sim/problems/builtin.hpp"
#include "transport/json_text.hpp"

namespace {

using evo::algorithms::Problem;

struct Problems {
  std::vector<std::unique_ptr<const Problem>> all;     // every built-in problem, defaults
  std::vector<const Problem*> cheap;                   // evaluated when a genome fits
  Problems() {
    for (const auto& [name, summary] : evo::sim::builtin_problems().list()) {
      if (name == "external") continue;  // needs a program of the user's (problem.external)
      evo::proto::ProblemSpec spec;
      spec.set_name(name);
      all.push_back(evo::sim::builtin_problems().make(spec));
      if (name.rfind("bench.sinc", 0) == 0 || name.rfind("bench.rastrigin", 0) == 0 || name == "uf.toy") {
        cheap.push_back(all.back().get());
      }
    }
  }
};

template <class Message>
void print_json(const uint8_t* data, size_t size) {
  Message message;
  if (!message.ParseFromArray(data, static_cast<int>(size))) return;
  const std::string json = evo::transport::message_json(message);
  if (json.empty() || json.front() != '{' || json.back() != '}') __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const Problems problems;
  if (size < 1) return 0;
  const uint8_t kind = data[0] % 9;
  ++data;
  --size;
  try {
    switch (kind) {
      case 0: {
        evo::proto::EvalTask task;
        if (!task.ParseFromArray(data, static_cast<int>(size))) return 0;
        for (const auto& problem : problems.all) {
          try {
            evo::algorithms::make_representation(problem->schema(), {})->validate(task.genome());
          } catch (const evo::InvalidInput&) {
          }
        }
        for (const Problem* problem : problems.cheap) {
          try {
            (void)problem->evaluate(task.genome(), task.seed());
          } catch (const evo::InvalidInput&) {
          }
        }
        break;
      }
      case 1: {
        evo::proto::JobAnnouncement announcement;
        if (!announcement.ParseFromArray(data, static_cast<int>(size))) return 0;
        (void)evo::coordinator::validate_job(announcement.spec(), evo::sim::builtin_problems());
        break;
      }
      case 2: print_json<evo::proto::EvalResult>(data, size); break;
      case 3: print_json<evo::proto::WorkRequest>(data, size); break;
      case 4: print_json<evo::proto::WorkerStatus>(data, size); break;
      case 5: print_json<evo::proto::StatsSample>(data, size); break;
      case 6: print_json<evo::proto::MigrationEvent>(data, size); break;
      case 7: print_json<evo::proto::BestIndividual>(data, size); break;
      default: print_json<evo::proto::JobStatus>(data, size); break;
    }
  } catch (const evo::InvalidInput&) {
  }
  return 0;
}
