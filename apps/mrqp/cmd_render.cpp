// `mrqp render CONFIG --time T`: one frame of a scenario at simulated time T, as PNG.

#include <fmt/format.h>

#include <iostream>

#include "command.hpp"
#include "mrqp/run/run.hpp"

namespace mrqp::app {
namespace {

struct RenderOptions {
  std::string config;
  std::vector<std::string> set;
  std::vector<std::string> pluginPaths;
  double time = 0;
  std::string out;
};

int run(const RenderOptions& o) {
  auto scenario = loadScenario(o.config, o.set, {o.pluginPaths.begin(), o.pluginPaths.end()});
  const std::filesystem::path out =
      o.out.empty() ? std::filesystem::path("out") / (scenario->name() + "_render")
                    : std::filesystem::path(o.out);
  RunOptions ro;
  ro.out = out;
  ro.stopAt = o.time;
  ro.extraSnapshots = {o.time};
  const RunSummary s = runScenario(*scenario, ro);
  if (s.snapshots.empty()) {
    std::cerr << "mrqp render: the run stopped before t = " << o.time << " s: " << s.reason << "\n";
    return kExitFailure;
  }
  std::cout << s.snapshots.back() << "\n";
  return kExitSuccess;
}

void addRenderCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd =
      app.add_subcommand("render", "Render one frame of a scenario at simulated time T (PNG)");
  cmd->add_option("config", o->config, "Scenario YAML")->required()->transform(scenarioArgument());
  cmd->add_option("--time", o->time, "Simulated time (s)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", o->set, "Override a config key (repeatable)");
  cmd->add_option(
      "--plugin-path", o->pluginPaths,
      "Extra folder to search for plugins, like plugin_paths: in the YAML (repeatable)");
  cmd->add_option("--out", o->out, "Output folder");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(30, addRenderCommand);

}  // namespace mrqp::app
