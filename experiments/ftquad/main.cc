// ftquad: simulate, tune and verify the fixed-time adaptive neural backstepping quadrotor controller.
#include <iostream>

#include "commands.h"
#include "output.h"

namespace ftq::cli {
std::vector<CommandAdder>& CommandRegistry() {
  static std::vector<CommandAdder> registry;
  return registry;
}
}  // namespace ftq::cli

int main(int argc, char** argv) {
  CLI::App app{"ftquad — fixed-time adaptive neural backstepping control of a quadrotor"};
  app.require_subcommand(1);
  ftq::cli::Runner run;
  for (auto add : ftq::cli::CommandRegistry()) add(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : ftq::cli::kExitBadInput;
  }
  return run ? run() : ftq::cli::kExitBadInput;
}
