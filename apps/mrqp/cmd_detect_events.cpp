// `mrqp detect-events DEMO.bvh --scene DEMO.scene.yaml`: proposes the contact events of a
// demonstration with an event-detector plugin and prints them as a contact-event file.

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "command.hpp"
#include "motion_file.hpp"
#include "mrqp/error.hpp"
#include "mrqp/mocap/bvh.hpp"
#include "mrqp/mocap/demo_scene.hpp"
#include "mrqp/mocap/event_detector.hpp"
#include "mrqp/mocap/mvnx.hpp"
#include "mrqp/plugin/registry.hpp"

namespace mrqp::app {
namespace {

namespace fs = std::filesystem;

struct DetectOptions {
  std::string motion;
  std::string scene;
  std::string mapping;
  std::string out;
  std::string detector = "kinematic";
  std::vector<std::string> params;
  std::vector<std::string> pluginPaths;
};

HumanMotion loadMotion(const DetectOptions& o) {
  if (auto motion = readMotionFile(o.motion, o.mapping)) return std::move(*motion);
  throw ConfigError(fmt::format("{}: expected a .bvh or .mvnx file", o.motion));
}

int run(const DetectOptions& o) {
  const HumanMotion motion = loadMotion(o);
  const DemoScene scene = loadDemoScene(o.scene);

  PluginRegistry registry;
  for (const auto& p : o.pluginPaths) registry.addSearchPath(p);
  registry.loadAll();
  ConfigNode node = ConfigNode::loadString(fmt::format("type: {}\n", o.detector), "detect-events");
  for (const std::string& kv : o.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(fmt::format("--set {}: expected KEY=VALUE", kv));
    node.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  const auto detector = registry.createEventDetector(node);

  ContactEventFile events = detector->detect(motion, scene);
  // Paths as the annotated files write them: relative to the file being written.
  const fs::path outDir = o.out.empty() ? fs::current_path() : fs::absolute(o.out).parent_path();
  events.motion = fs::absolute(o.motion).lexically_relative(outDir).string();
  events.scene = fs::absolute(o.scene).lexically_relative(outDir).string();
  std::string header = fmt::format(
      "contact events of {} proposed by the '{}' event detector\n"
      "(times in s of the demonstration; review before use)",
      fs::path(o.motion).filename().string(), o.detector);
  // What the detector could not see is said on stderr and kept in the file's header.
  for (const std::string& note : events.notes) {
    std::cerr << "detect-events: note: " << note << "\n";
    header += "\nnote: " + note;
  }
  const std::string text = formatContactEvents(events, header);
  if (o.out.empty()) {
    std::cout << text;
    return kExitSuccess;
  }
  std::ofstream f(o.out);
  if (!(f << text)) throw Error(fmt::format("{}: cannot be written", o.out));
  std::cout << fmt::format("detect-events: {} initial contacts and {} events written to {}\n",
                           events.initial.size(), events.events.size(), o.out);
  return kExitSuccess;
}

void addDetectEventsCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<DetectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "detect-events",
      "Propose the contact events of a demonstration (BVH or MVNX) in its scene, in the "
      "contact-event file format");
  cmd->add_option("motion", o->motion, "BVH or MVNX demonstration")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--scene", o->scene, "Scene YAML (environment surfaces and objects)")
      ->required()
      ->check(CLI::ExistingFile);
  addMappingOption(*cmd, o->mapping);
  cmd->add_option("--out", o->out, "Write the events to this file instead of printing them");
  cmd->add_option("--detector", o->detector, "Event detector type")->capture_default_str();
  cmd->add_option("--set", o->params,
                  "Detector parameter KEY=VALUE (repeatable; see mrqp plugins)");
  cmd->add_option("--plugin-path", o->pluginPaths, "Extra folder to search for plugins");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(55, addDetectEventsCommand);

}  // namespace mrqp::app
