#pragma once
// The bounds on every size evo takes from a user or from the network, in one place: a job
// file, `--set` overrides, command-line flags and DDS samples are checked against them before
// anything is built from them, so a typo or a hostile sample is refused with an error (exit 2,
// or a counted rejection on the wire) instead of a huge allocation. Each bound is far above
// what a real job uses (the shipped examples run 1 to 4 demes of at most 500 individuals
// with migration counts and genomes to match) and keeps the memory a job may claim to a few GiB at most.
// docs/job-files.md ("Limits") lists them; tests/coordinator/input_limits_test.cpp and
// tests/e2e/bad_input_e2e_test.cpp check that each is enforced.

#include <cstddef>
#include <cstdint>

namespace evo::limits {

// ----- Files -----

/// A job file (text format or JSON), checked before it is read. The largest shipped job file
/// is under 3 KiB and a genome written inline a few tens of KiB; text format parses at about
/// 1 MiB per second with locations recorded, so 4 MiB bounds the parse to a few seconds.
inline constexpr std::uintmax_t kMaxJobFileBytes = std::uintmax_t{4} << 20;
/// One `--set FIELD.PATH=VALUE` argument, and the number of them on one command line.
inline constexpr std::size_t kMaxSetArgumentBytes = std::size_t{64} << 10;
inline constexpr std::size_t kMaxSetArguments = 1024;

/// Methods of an experiment set (`evo experiment`), a grid's cartesian product included:
/// every method's job is loaded before the first run, and each is run `runs` times.
inline constexpr std::size_t kMaxExperimentMethods = 4096;

// ----- The population of a job -----

/// Demes (islands) of a job: the island model scans them round-robin and migration
/// topologies are O(demes^2) at worst (FULLY_CONNECTED); clusters run tens to hundreds.
inline constexpr std::uint32_t kMaxDemes = 4096;
/// Individuals in one deme (demes.size).
inline constexpr std::uint32_t kMaxDemeSize = 1'000'000;
/// Individuals in all demes together (demes.count x demes.size): each costs a genome and a
/// few hundred bytes of bookkeeping, so two million stay within about 1 GiB for short genomes.
inline constexpr std::uint64_t kMaxIndividuals = 2'000'000;
/// Genome values (genes, or LGP instruction words) in all demes together at the genomes'
/// largest (individuals x the schema's largest genome): 10^8 values are 800 MB as doubles.
inline constexpr std::uint64_t kMaxPopulationValues = 100'000'000;
/// Values of one genome at its largest (vector genes; LGP programs x max_length x 4; gait
/// max_states x (servos + 1); utility terms x (variables + 1)): 2^22, the largest LGP genome
/// its parameters allow (16 programs of 65 536 instructions).
inline constexpr std::uint64_t kMaxGenomeValues = std::uint64_t{1} << 22;

// ----- Other repeated or sized fields of a job -----

/// Entries of problem.params plus problem.options (the untyped parameter maps).
inline constexpr std::size_t kMaxProblemParameters = 1024;
/// dispatch.workers names, initial_population.randomise entries, external command words and
/// environment entries, vector creep_range_pattern values: each list at most this long.
inline constexpr std::size_t kMaxListEntries = 65536;
/// dispatch.reuse_capacity: 24 bytes of key per remembered genome, 384 MiB at the bound.
inline constexpr std::uint32_t kMaxReuseCapacity = std::uint32_t{1} << 24;

// ----- The wire -----

/// One DDS sample's body (a serialised protobuf message): bounded by the largest genome
/// (kMaxGenomeValues as varints or doubles, 32 MiB) with room to spare. A larger body is
/// dropped and counted as a rejected sample before it is parsed; a job whose announcement
/// (its JobSpec, with an inline seed population) would exceed it is refused when loaded.
inline constexpr std::size_t kMaxMessageBytes = std::size_t{64} << 20;
/// Cyclone DDS's Internal/MaxSampleSize in evo's loopback configuration: the body plus the
/// envelope's key and job name, so Cyclone itself drops a larger sample before reassembling it.
inline constexpr std::size_t kMaxSampleBytes = kMaxMessageBytes + (std::size_t{64} << 10);

// ----- Names -----

/// A worker name (`evo worker --name`, the names in dispatch.workers): [A-Za-z0-9_.-]{1,96},
/// the names a coordinator serves (coordinator/worker_table.hpp).
inline constexpr std::size_t kMaxWorkerNameLength = 96;

}  // namespace evo::limits
