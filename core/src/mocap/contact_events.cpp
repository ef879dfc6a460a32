#include "mrqp/mocap/contact_events.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mrqp {
namespace {

ContactEvent parseEntry(const ConfigNode& n, bool initial) {
  if (!n.isMap())
    n.fail("expected a map like {time: 1.0, type: make, pair: robot-environment, ...}");
  ContactEvent e;
  e.location = n.location();
  const std::string pair =
      n.getChoice("pair", {"robot-environment", "robot-object", "object-environment"});
  e.pair = pair == "robot-environment" ? ContactPair::RobotEnvironment
           : pair == "robot-object"    ? ContactPair::RobotObject
                                       : ContactPair::ObjectEnvironment;
  std::vector<std::string> keys{"pair"};
  if (!initial) keys.insert(keys.end(), {"time", "type"});
  switch (e.pair) {
    case ContactPair::RobotEnvironment:
      keys.insert(keys.end(), {"link", "environment", "surface"});
      break;
    case ContactPair::RobotObject:
      keys.insert(keys.end(), {"link", "object", "surface"});
      break;
    case ContactPair::ObjectEnvironment:
      keys.insert(keys.end(), {"object", "surface", "environment", "environment_surface"});
      break;
  }
  // A key of another pair is a mistake worth its own message (checkKeys lists the allowed).
  for (const std::string& k : n.keys()) {
    if (std::find(keys.begin(), keys.end(), k) != keys.end()) continue;
    if (initial && (k == "time" || k == "type"))
      n[k].fail("initial contacts hold at time 0 and take no time or type");
    if (k == "link" || k == "object" || k == "environment" || k == "environment_surface")
      n[k].fail(
          fmt::format("a {} contact takes no '{}' (keys: {})", pair, k, fmt::join(keys, ", ")));
  }
  n.checkKeys(keys);
  if (!initial) {
    const ConfigNode t = n.required("time");
    e.time = t.as<double>();
    if (!std::isfinite(e.time) || e.time < 0) t.fail("expected a time >= 0 (s)");
    e.type = n.getChoice("type", {"make", "break"}) == "make" ? ContactEventType::Make
                                                              : ContactEventType::Break;
  }
  const auto name = [&](std::string_view key) {
    const ConfigNode c = n.required(key);
    std::string v = c.as<std::string>();
    if (v.empty()) c.fail("expected a non-empty name");
    return v;
  };
  if (e.pair != ContactPair::ObjectEnvironment) {
    const ConfigNode l = n.required("link");
    e.link = l.as<std::string>();
    const auto& names = robotSurfaceNames();
    if (std::find(names.begin(), names.end(), e.link) == names.end())
      l.fail(fmt::format("unknown robot surface '{}' (expected one of {})", e.link,
                         fmt::join(names, ", ")));
  }
  if (e.pair != ContactPair::RobotEnvironment) e.object = name("object");
  if (e.pair != ContactPair::RobotObject) e.environment = name("environment");
  if (e.pair == ContactPair::RobotEnvironment)
    e.surface = n.get<std::string>("surface", "");
  else
    e.surface = name("surface");
  if (e.pair == ContactPair::ObjectEnvironment)
    e.environmentSurface = n.get<std::string>("environment_surface", "");
  return e;
}

std::string entryYaml(const ContactEvent& e, bool initial) {
  std::string s = "{";
  if (!initial) s += fmt::format("time: {:.3f}, type: {}, ", e.time, toString(e.type));
  s += fmt::format("pair: {}", toString(e.pair));
  if (!e.link.empty()) s += fmt::format(", link: {}", e.link);
  if (!e.object.empty()) s += fmt::format(", object: {}", e.object);
  if (!e.surface.empty()) s += fmt::format(", surface: {}", e.surface);
  if (!e.environment.empty()) s += fmt::format(", environment: {}", e.environment);
  if (!e.environmentSurface.empty())
    s += fmt::format(", environment_surface: {}", e.environmentSurface);
  return s + "}";
}

}  // namespace

const char* toString(ContactPair pair) {
  switch (pair) {
    case ContactPair::RobotEnvironment:
      return "robot-environment";
    case ContactPair::RobotObject:
      return "robot-object";
    case ContactPair::ObjectEnvironment:
      return "object-environment";
  }
  return "?";
}

const char* toString(ContactEventType type) {
  return type == ContactEventType::Make ? "make" : "break";
}

const std::vector<std::string>& robotSurfaceNames() {
  static const std::vector<std::string> names{"LeftFoot",  "RightFoot",   "LeftHand",
                                              "RightHand", "LeftGripper", "RightGripper"};
  return names;
}

std::string ContactEvent::describe() const {
  const std::string first =
      pair == ContactPair::ObjectEnvironment ? fmt::format("{}:{}", object, surface) : link;
  const std::string second =
      pair == ContactPair::RobotObject ? fmt::format("{}:{}", object, surface)
      : pair == ContactPair::RobotEnvironment
          ? (surface.empty() ? environment : fmt::format("{}:{}", environment, surface))
          : (environmentSurface.empty() ? environment
                                        : fmt::format("{}:{}", environment, environmentSurface));
  return fmt::format("{} {} {}/{} at {} s", toString(type), toString(pair), first, second, time);
}

ContactEventFile parseContactEvents(const ConfigNode& root) {
  if (!root.isMap()) root.fail("expected a map with an 'events' list");
  root.checkKeys({"motion", "scene", "initial", "events"});
  ContactEventFile f;
  f.motion = root.get<std::string>("motion", "");
  f.scene = root.get<std::string>("scene", "");
  if (root.has("initial")) {
    const ConfigNode init = root["initial"];
    if (!init.isSequence() && !init.isNull()) init.fail("expected a list of contacts");
    if (init.isSequence())
      for (const ConfigNode& c : init.elements()) f.initial.push_back(parseEntry(c, true));
  }
  const ConfigNode events = root.required("events");
  if (!events.isSequence() && !events.isNull()) events.fail("expected a list of events");
  if (events.isSequence()) {
    for (const ConfigNode& c : events.elements()) {
      ContactEvent e = parseEntry(c, false);
      if (!f.events.empty() && e.time < f.events.back().time)
        c["time"].fail(fmt::format("events must be sorted by time: {} s comes after {} s ({})",
                                   e.time, f.events.back().time, f.events.back().location));
      f.events.push_back(std::move(e));
    }
  }
  return f;
}

ContactEventFile loadContactEventFile(const std::filesystem::path& file) {
  return parseContactEvents(ConfigNode::loadFile(file));
}

std::vector<ContactEvent> loadContactEvents(const std::filesystem::path& file) {
  return loadContactEventFile(file).events;
}

std::string formatContactEvents(const ContactEventFile& file, const std::string& headerComment) {
  std::string out;
  std::istringstream lines(headerComment);
  for (std::string line; std::getline(lines, line);)
    out += line.empty() ? "#\n" : "# " + line + "\n";
  if (!file.motion.empty()) out += fmt::format("motion: {}\n", file.motion);
  if (!file.scene.empty()) out += fmt::format("scene: {}\n", file.scene);
  if (!file.initial.empty()) {
    out += "initial:\n";
    for (const ContactEvent& e : file.initial) out += "  - " + entryYaml(e, true) + "\n";
  }
  out += file.events.empty() ? "events: []\n" : "events:\n";
  for (const ContactEvent& e : file.events) out += "  - " + entryYaml(e, false) + "\n";
  return out;
}

}  // namespace mrqp
