// Fuzz target: the command line of every evo command, parsed and checked as `evo COMMAND`
// does before it runs (cli/command_line.hpp: options, numeric ranges, names, folders, --set
// syntax and bounds), and the --set overrides applied to the embedded default job and
// validated. Nothing is loaded from disk, started or connected. The input is argv: byte 0
// picks the command, the rest is its arguments separated by NUL bytes.
// InvalidInput is the expected answer to bad arguments; nothing may crash, hang or leak.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "cli/command_line.hpp"
#include "coordinator/job_file.hpp"
#include "sim/plugins.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const auto& commands = evo::cli::command_names();
  const std::string command = commands[data[0] % commands.size()];
  std::vector<std::string> words = {"evo", command};
  std::string word;
  for (size_t i = 1; i < size; ++i) {
    if (data[i] == 0) {
      words.push_back(word);
      word.clear();
    } else {
      word += static_cast<char>(data[i]);
    }
  }
  if (size > 1) words.push_back(word);
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  try {
    const evo::cli::Args args =
        evo::cli::parse_command_line(command, static_cast<int>(words.size()), argv.data());
    if (!args.values("set").empty()) {
      auto job = evo::coordinator::load_job_from_text(evo::coordinator::default_job_text(),
                                                      "<default job>", evo::sim::process_problems());
      evo::cli::apply_set_options(args, job);
    }
  } catch (const evo::InvalidInput&) {
  }
  return 0;
}
