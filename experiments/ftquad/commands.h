// Subcommands of `ftquad`. Each lives in its own <name>_command.cc and registers itself with
// FTQ_REGISTER_COMMAND, so adding a command touches no other file.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace ftq::cli {

/// A subcommand's callback sets `run`, which main calls after parsing; it returns the exit code.
using Runner = std::function<int()>;
using CommandAdder = void (*)(CLI::App& app, Runner& run);

/// Commands in registration order (the order of static initialisation: unspecified across files;
/// main sorts the help listing by name).
std::vector<CommandAdder>& CommandRegistry();

struct CommandRegistration {
  explicit CommandRegistration(CommandAdder add) { CommandRegistry().push_back(add); }
};

#define FTQ_REGISTER_COMMAND(adder) \
  static const ::ftq::cli::CommandRegistration ftq_registration_##adder{&adder}

}  // namespace ftq::cli
