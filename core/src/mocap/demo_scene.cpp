#include "mrqp/mocap/demo_scene.hpp"

#include <fmt/format.h>

#include <sstream>

#include "mrqp/error.hpp"

namespace mrqp {

const SceneSurface& SceneEntity::surface(std::string_view n) const {
  for (const SceneSurface& s : surfaces)
    if (s.name == n) return s;
  std::string names;
  for (const SceneSurface& s : surfaces) names += (names.empty() ? "" : ", ") + s.name;
  throw Error(fmt::format("{} has no surface '{}' (surfaces: {})", name, n, names));
}

SE3 SceneEntity::surfaceInWorld(std::string_view n, const SE3& p, double angle) const {
  const SE3 hinge(rpyToMatrix(Eigen::Vector3d(0, 0, angle)), Eigen::Vector3d::Zero());
  return shape == "door" ? p * hinge * surface(n).pose : p * surface(n).pose;
}

const SceneEntity& DemoScene::entity(std::string_view n) const {
  for (const SceneEntity& e : entities)
    if (e.name == n) return e;
  std::string names;
  for (const SceneEntity& e : entities) names += (names.empty() ? "" : ", ") + e.name;
  throw Error(fmt::format("scene {} has no entity '{}' (entities: {})", demo, n, names));
}

namespace {

std::string num(double v) {
  std::string s = fmt::format("{:.4f}", v);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}
std::string list(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}
std::string poseKeys(const SE3& p) {
  return fmt::format("xyz: {}, rpy: {}", list(p.translation()), list(matrixToRpy(p.rotation())));
}

SE3 readPose(const ConfigNode& n) {
  const Eigen::Vector3d xyz = n.get<Eigen::Vector3d>("xyz", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = n.get<Eigen::Vector3d>("rpy", Eigen::Vector3d::Zero());
  return SE3(rpyToMatrix(rpy), xyz);
}

SceneEntity readEntity(const std::string& name, const ConfigNode& n, bool object) {
  SceneEntity e;
  e.name = name;
  e.isObject = object;
  std::vector<std::string> keys{"shape", "size", "xyz", "rpy", "surfaces"};
  if (object) keys.insert(keys.end(), {"mass", "final", "hinge"});
  n.checkKeys(keys);
  e.shape = n.getChoice("shape", {"plane", "box", "door"});
  if (e.shape != "plane") e.size = n.get<Eigen::Vector3d>("size");
  e.pose = readPose(n);
  if (object) {
    e.mass = n.getNonNegative("mass", 0.0);
    if (n.has("final")) {
      n["final"].checkKeys({"xyz", "rpy"});
      e.finalPose = readPose(n["final"]);
    }
    if (n.has("hinge")) {
      if (e.shape != "door") n["hinge"].fail("only a door has a hinge");
      n["hinge"].checkKeys({"initial", "final"});
      e.hingeInitial = n["hinge"].get<double>("initial", 0.0);
      e.hingeFinal = n["hinge"].get<double>("final", 0.0);
    }
  }
  const ConfigNode surfaces = n["surfaces"];
  if (surfaces.isDefined() && !surfaces.isMap()) surfaces.fail("expected a map of surfaces");
  if (surfaces.isMap())
    for (const std::string& sn : surfaces.keys()) {
      const ConfigNode s = surfaces[sn];
      s.checkKeys({"xyz", "rpy", "size"});
      e.surfaces.push_back({sn, readPose(s), s.get<Eigen::Vector2d>("size")});
    }
  return e;
}

}  // namespace

DemoScene parseDemoScene(const ConfigNode& root) {
  root.checkKeys({"demo", "motion", "events", "human", "environment", "objects"});
  DemoScene s;
  s.demo = root.get<std::string>("demo");
  s.motion = root.get<std::string>("motion", "");
  s.events = root.get<std::string>("events", "");
  if (root.has("human")) {
    root["human"].checkKeys({"height", "mass"});
    s.humanHeight = root["human"].getPositive("height", 1.75);
    s.humanMass = root["human"].getPositive("mass", 70.0);
  }
  for (const char* group : {"environment", "objects"}) {
    const ConfigNode g = root[group];
    if (!g.isDefined() || g.isNull()) continue;
    if (!g.isMap()) g.fail("expected a map from names to entities");
    for (const std::string& name : g.keys())
      s.entities.push_back(readEntity(name, g[name], std::string_view(group) == "objects"));
  }
  return s;
}

DemoScene loadDemoScene(const std::filesystem::path& file) {
  return parseDemoScene(ConfigNode::loadFile(file));
}

std::string formatDemoScene(const DemoScene& scene, const std::string& headerComment) {
  std::string out;
  std::istringstream lines(headerComment);
  for (std::string line; std::getline(lines, line);)
    out += line.empty() ? "#\n" : "# " + line + "\n";
  out +=
      fmt::format("demo: {}\nmotion: {}\nevents: {}\nhuman: {{height: {}, mass: {}}}\n", scene.demo,
                  scene.motion, scene.events, num(scene.humanHeight), num(scene.humanMass));
  for (bool objects : {false, true}) {
    bool any = false;
    for (const SceneEntity& e : scene.entities) {
      if (e.isObject != objects) continue;
      if (!any) out += objects ? "objects:\n" : "environment:\n";
      any = true;
      out += fmt::format("  {}:\n    shape: {}\n", e.name, e.shape);
      if (e.shape != "plane") out += fmt::format("    size: {}\n", list(e.size));
      out += fmt::format("    xyz: {}\n    rpy: {}\n", list(e.pose.translation()),
                         list(matrixToRpy(e.pose.rotation())));
      if (objects) out += fmt::format("    mass: {}\n", num(e.mass));
      if (e.finalPose) out += fmt::format("    final: {{{}}}\n", poseKeys(*e.finalPose));
      if (e.shape == "door")
        out += fmt::format("    hinge: {{initial: {}, final: {}}}\n", num(e.hingeInitial),
                           num(e.hingeFinal));
      out += "    surfaces:\n";
      for (const SceneSurface& s : e.surfaces)
        out += fmt::format("      {}: {{{}, size: {}}}\n", s.name, poseKeys(s.pose), list(s.size));
    }
  }
  return out;
}

}  // namespace mrqp
