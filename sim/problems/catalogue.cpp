#include "sim/problems/catalogue.hpp"

#include <sstream>

#include "algorithms/params.hpp"

namespace evo::sim {

std::string problems_markdown(const algorithms::ProblemRegistry& registry) {
  std::ostringstream out;
  out << "# Problems\n\n"
      << "Every problem evo has built in, with what its job file says. This page is generated: "
         "`evo problems --markdown > docs/problems.md` (a test fails when it is stale); "
         "`evo problems NAME` prints one entry, plugins' problems included.\n\n"
      << "Each problem takes its parameters as one message in the job's `problem` block (a "
         "misspelt name is an error naming the file, line and the message's fields). The robot "
         "problems share groups with one name each (`physics`, `servos`, `joints`, `noise`, "
         "`pushes`, `stop`; sim/problems/params/robot.proto), each problem with its own "
         "defaults, shown here.\n\n";
  for (const auto& [name, summary] : registry.list()) {
    out << "## " << name << "\n\n" << summary << ".\n\n";
    if (const auto* params = registry.params_descriptor(name)) {
      const auto* own = algorithms::problem_spec_field(*params);
      const std::string field = own != nullptr ? own->name() : "config";
      out << "Genome: " << algorithms::params_genome(*params) << ".\n\n"
          << "```protobuf\nproblem {\n  name: \"" << name << "\"\n  " << field
          << " { ... }\n}\n```\n\n"
          << algorithms::describe_params(*params, true) << "\n";
    } else if (const std::string help = registry.help(name); !help.empty()) {
      out << "```\n" << help << (help.back() == '\n' ? "" : "\n") << "```\n\n";
    } else {
      out << "Parameters: none declared.\n\n";
    }
  }
  return out.str();
}

}  // namespace evo::sim
