// mrqp: human demonstrations to humanoid whole-body manipulation, one multi-robot QP per tick.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "mrqp/error.hpp"

namespace mrqp::app {
std::vector<CommandEntry>& commandRegistry() {
  static std::vector<CommandEntry> entries;
  return entries;
}
}  // namespace mrqp::app

int main(int argc, char** argv) {
  using namespace mrqp::app;
  CLI::App app{
      "mrqp: retarget human whole-body manipulation onto humanoid robots with a "
      "multi-robot QP.\nRun 'mrqp COMMAND --help' for a command's options."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("mrqp 0.1.0"));
  Action action;
  auto commands = commandRegistry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const CommandEntry& c : commands) c.add(app, action);
  if (argc > 1 && argv[1][0] != '-') {
    // CLI11 would only say "The following argument was not expected": name the command.
    std::vector<std::string> names;
    for (const CLI::App* sub :
         std::as_const(app).get_subcommands([](const CLI::App*) { return true; }))
      names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::cerr << fmt::format(
          "mrqp: error: unknown command '{}' (commands: {}); see mrqp --help\n", argv[1],
          fmt::join(names, ", "));
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints help and version as "errors" with status 0.
    int rc = app.exit(e);
    return rc == 0 ? 0 : kExitBadInput;
  }
  try {
    return action ? action() : kExitSuccess;
  } catch (const mrqp::Error& e) {
    std::cerr << "mrqp: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "mrqp: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
}
