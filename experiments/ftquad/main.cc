// ftquad: simulate, tune and verify the fixed-time adaptive neural backstepping quadrotor controller.
#include <iostream>
#include <new>
#include <stdexcept>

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
    // "ftquad simulat": CLI11 would only say that a subcommand is required
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
      std::cerr << "ftquad: unknown command '" << argv[1] << "' (commands: " << names
                << "); ftquad --help lists them\n";
      return ftq::cli::kExitBadInput;
    }
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // "ftquad verify: --threads: threads = -1 violates ...", like every other bad input
    std::string cmd = "ftquad";
    for (const CLI::App* sub : app.get_subcommands()) cmd += " " + sub->get_name();
    std::cerr << cmd << ": " << e.what() << "\nRun with --help for more information.\n";
    return ftq::cli::kExitBadInput;
  }
  if (!run) return ftq::cli::kExitBadInput;
  ftq::cli::SetCommandLine(argc, argv);
  // Commands catch what they expect; anything that still escapes is reported, never an abort.
  const std::string name = "ftquad " + app.get_subcommands().front()->get_name();
  try {
    return run();
  } catch (const std::invalid_argument& e) {  // ftq::FieldError, ftq::ConfigError: bad input
    std::cerr << name << ": " << e.what() << '\n';
    return ftq::cli::kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << name << ": out of memory\n";
    return ftq::cli::kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << '\n';
    return ftq::cli::kExitFailure;
  } catch (...) {
    std::cerr << name << ": unexpected error\n";
    return ftq::cli::kExitFailure;
  }
}
