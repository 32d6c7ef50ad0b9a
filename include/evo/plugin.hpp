#pragma once
// The evo SDK: write a problem of your own and load it into evo without changing evo.
//
// A problem plugin is a shared library with one entry point written with EVO_PROBLEM_PLUGIN:
//
//     #include <evo/plugin.hpp>
//
//     class Sphere final : public evo::Problem { ... name(), schema(), evaluate() ... };
//
//     EVO_PROBLEM_PLUGIN(registry) {
//       registry.add<SphereParams>([](const SphereParams& params, const evo::ProblemSpec&) {
//         return std::make_unique<const Sphere>(params.dimension());
//       });
//     }
//
// where SphereParams is the plugin's own parameter message (a .proto whose fields carry their
// meaning, default and bounds: proto/options.proto), built by CMake with
// `find_package(evo CONFIG REQUIRED)` and
// `evo_add_problem_plugin(my_plugin my_plugin.cpp PROTOS sphere.proto)`, and loaded with `evo ... --plugin
// libmy_plugin.so` or through EVO_PLUGIN_PATH (docs/plugins.md).
//
// What a problem promises (algorithms/problem.hpp): evaluate() is const, thread-safe and
// deterministic for a genome and seed; it throws evo::InvalidInput for a genome that does not
// fit schema() (genomes come from the network); any exception it throws fails that evaluation
// (retried per dispatch.max_attempts, then fitness -inf), never the worker. Fitness is
// maximised unless the job says `problem { minimize: true }`.
//
// Everything evo's own problems use is available to a plugin: the representations (real and
// integer vectors, LGP, utility functions, gaits) through GenomeSchema, and the sim layer
// (ODE worlds, articulated robots from model files, sensors: "sim/..." headers).
//
// Compatibility: a plugin runs only in the evo it was built against. The entry point records
// evo's version, the plugin ABI and the protobuf version; the loader refuses a plugin whose
// record differs, naming both versions, before it registers anything.

#include <cstdint>

#include "algorithms/contracts.hpp"
#include "algorithms/problem.hpp"
#include "evo/version.hpp"
#include "proto/evo.pb.h"
#include "sim/problems/detail/real_genome.hpp"

namespace evo {

// The names a problem needs, without the layer they live in.
using algorithms::BatchItem;
using algorithms::BatchOutcome;
using algorithms::Evaluation;
using algorithms::Problem;
using algorithms::ProblemRegistry;
using proto::Genome;
using proto::GenomeSchema;
using proto::ProblemSpec;

// Helpers for vector genomes: real_genes(genome, dimension, problem) checks a REAL_VECTOR
// genome and returns its genes; real_schema(dimension, lower, upper) describes one. Each
// throws InvalidInput naming the field (sim/problems/detail/real_genome.hpp).
using sim::detail::real_genes;
using sim::detail::real_schema;

/// What a plugin's entry point records of the evo it was built against (EVO_PROBLEM_PLUGIN
/// writes it; the loader compares it with its own before calling the plugin).
struct PluginInfo {
  std::uint32_t abi;            // EVO_PLUGIN_ABI
  const char* evo_version;      // EVO_VERSION
  std::uint32_t protobuf;       // GOOGLE_PROTOBUF_VERSION
  const char* name;             // the plugin's name (evo_add_problem_plugin's target name)
};

}  // namespace evo

#ifndef EVO_PLUGIN_NAME
#define EVO_PLUGIN_NAME "unnamed"
#endif

#define EVO_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// Defines the plugin's entry point; the braces that follow are its body, with `registry` an
/// evo::ProblemRegistry& to add the plugin's problems to. An exception thrown here fails the
/// plugin's loading with its message.
#define EVO_PROBLEM_PLUGIN(registry)                                                      \
  static void evo_plugin_register_problems(::evo::ProblemRegistry& registry);            \
  EVO_PLUGIN_EXPORT const ::evo::PluginInfo* evo_plugin_info() {                          \
    static const ::evo::PluginInfo info{EVO_PLUGIN_ABI, EVO_VERSION, GOOGLE_PROTOBUF_VERSION, \
                                        EVO_PLUGIN_NAME};                                  \
    return &info;                                                                          \
  }                                                                                        \
  EVO_PLUGIN_EXPORT void evo_plugin_register(::evo::ProblemRegistry& r) {                 \
    evo_plugin_register_problems(r);                                                       \
  }                                                                                        \
  static void evo_plugin_register_problems(::evo::ProblemRegistry& registry)
