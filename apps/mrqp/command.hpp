#pragma once
// Subcommands of the `mrqp` command. Each registers itself on the CLI11 app and sets the
// function main() runs once the command line is parsed.

#include <CLI/CLI.hpp>
#include <functional>

namespace mrqp::app {

/// What a parsed subcommand runs; returns the process exit status.
using Action = std::function<int()>;

/// Exit statuses shared by every subcommand.
enum ExitStatus : int {
  kExitSuccess = 0,   ///< Done, or the scenario succeeded.
  kExitFailure = 1,   ///< The scenario failed (fell, dropped, QP failure) or a check failed.
  kExitBadInput = 2,  ///< Bad input: configuration, model, files, command line.
};

void addModelCommand(CLI::App& app, Action& action);
void addPluginsCommand(CLI::App& app, Action& action);

}  // namespace mrqp::app
