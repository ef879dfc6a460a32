#pragma once
// Subcommands of the `mrqp` command. Each cmd_*.cpp registers itself with MRQP_COMMAND, so
// adding a subcommand is adding one file: main() asks every registered one to add itself
// to the CLI11 app, and runs the Action the parsed one set.

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

#include "mrqp/config/search_path.hpp"
#include "mrqp/error.hpp"

namespace mrqp::app {

/// What a parsed subcommand runs; returns the process exit status.
using Action = std::function<int()>;

/// Exit statuses shared by every subcommand.
enum ExitStatus : int {
  kExitSuccess = 0,        ///< Done, or the scenario succeeded.
  kExitFailure = 1,        ///< The scenario failed (fell, dropped, QP failure) or a check failed.
  kExitBadInput = 2,       ///< Bad input: configuration, model, files, command line.
  kExitInterrupted = 130,  ///< Stopped by SIGINT or SIGTERM (outputs written, marked so).
};

/// Adds one subcommand to `app`; its callback stores what to run in `action`.
using AddCommand = void (*)(CLI::App& app, Action& action);

/// A registered subcommand; `order` sorts `mrqp --help`.
struct CommandEntry {
  int order;
  AddCommand add;
};
/// Every registered subcommand.
std::vector<CommandEntry>& commandRegistry();

/// For a scenario argument (`->transform(scenarioArgument())`): replaces a name such as
/// `box_lift` by the file findScenarioFile() finds; a path to an existing file is kept. Not
/// found is a command-line error (exit 2) that lists the folders searched.
inline CLI::Validator scenarioArgument() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        try {
          value = findScenarioFile(value).string();
          return "";
        } catch (const Error& e) {
          return e.what();
        }
      },
      "NAME|FILE");
}

/// Registers a subcommand at static-initialization time.
struct CommandRegistration {
  CommandRegistration(int order, AddCommand add) { commandRegistry().push_back({order, add}); }
};

}  // namespace mrqp::app

#define MRQP_COMMAND_CAT2(a, b) a##b
#define MRQP_COMMAND_CAT(a, b) MRQP_COMMAND_CAT2(a, b)
/// Registers `addFunction` (void(CLI::App&, Action&)) as a subcommand sorted by `order`.
#define MRQP_COMMAND(order, addFunction)                                                  \
  static const ::mrqp::app::CommandRegistration MRQP_COMMAND_CAT(mrqpCommand_, __LINE__)( \
      order, addFunction)
