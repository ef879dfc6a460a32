// `mrqp model`: load a URDF (or a robot module YAML) and print what the loader made of it,
// like check_urdf but for the loaded model: tree, limits, mass, CoM, link placements.

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "command.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/urdf.hpp"
#if MRQP_HAVE_SIM
#include "mrqp/sim/surface_proposal.hpp"
#endif

namespace mrqp::app {
namespace {

struct ModelOptions {
  std::string file;
  std::vector<std::string> packagePaths;
  std::vector<std::string> q;
  std::string posture;
  bool json = false;
  bool selfCheck = false;
  bool strict = false;
  bool proposeSurfaces = false;
  int states = 20;
};

const char* jointTypeName(JointType t) {
  switch (t) {
    case JointType::Universe:
      return "fixed to world";
    case JointType::FreeFlyer:
      return "free flyer";
    case JointType::RevoluteX:
      return "revolute x";
    case JointType::RevoluteY:
      return "revolute y";
    case JointType::RevoluteZ:
      return "revolute z";
    case JointType::Revolute:
      return "revolute";
    case JointType::PrismaticX:
      return "prismatic x";
    case JointType::PrismaticY:
      return "prismatic y";
    case JointType::PrismaticZ:
      return "prismatic z";
    case JointType::Prismatic:
      return "prismatic";
  }
  return "?";
}

Model load(const ModelOptions& o, std::string* label) {
  UrdfOptions opt;
  opt.packagePaths.assign(o.packagePaths.begin(), o.packagePaths.end());
  opt.strict = o.strict;
  const std::filesystem::path file(o.file);
  const std::string ext = file.extension().string();
  if (ext == ".yaml" || ext == ".yml") {
    RobotModule mod;
    Model m = loadRobotModule(file, opt, &mod);
    if (label) *label = mod.defaultPosture;
    return m;
  }
  return loadUrdf(file, opt);
}

// A number, all of `text`, finite: what a configuration is made of.
double finiteNumber(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw ConfigError(fmt::format("{} is not a number", what));
  if (!std::isfinite(v)) throw ConfigError(fmt::format("{} is not a finite number", what));
  return v;
}

// A joint's value within its limits (the free flyer's coordinates have none).
void checkInRange(const Model& m, int body, const Eigen::VectorXd& q, const std::string& what) {
  const Body& b = m.body(body);
  if (b.jointType == JointType::FreeFlyer || b.jointType == JointType::Universe) return;
  const double lo = m.lowerPositionLimit()[b.idxQ], hi = m.upperPositionLimit()[b.idxQ];
  const double v = q[b.idxQ];
  if (v < lo || v > hi)
    throw ConfigError(fmt::format("{}: {} is outside the range of joint '{}', [{}, {}]", what, v,
                                  b.jointName, lo, hi));
}

Eigen::VectorXd configuration(const Model& m, const ModelOptions& o, std::string& label) {
  Eigen::VectorXd q = m.neutralConfiguration();
  if (!o.posture.empty()) {
    q = m.postureConfiguration(o.posture);
    label = o.posture;
  } else if (!label.empty()) {
    q = m.postureConfiguration(label);
  } else {
    label = "neutral";
  }
  if (o.q.empty()) return q;
  const bool named = o.q.front().find('=') != std::string::npos;
  if (!named) {
    if (static_cast<int>(o.q.size()) != m.nq())
      throw ConfigError(fmt::format(
          "--q: expected {} numbers (nq) or NAME=VALUE pairs, got {} values", m.nq(), o.q.size()));
    for (int i = 0; i < m.nq(); ++i) {
      const std::string& text = o.q[static_cast<std::size_t>(i)];
      q[i] = finiteNumber(text, fmt::format("--q: value {} '{}'", i, text));
    }
    for (int body = 1; body < m.numBodies(); ++body) checkInRange(m, body, q, "--q");
    normalize(m, q);
    label = "--q";
    return q;
  }
  for (const std::string& kv : o.q) {
    auto eq = kv.find('=');
    if (eq == std::string::npos) throw ConfigError(fmt::format("--q: '{}' is not NAME=VALUE", kv));
    const int body = m.jointId(kv.substr(0, eq));
    q[m.body(body).idxQ] = finiteNumber(kv.substr(eq + 1), fmt::format("--q: '{}': value", kv));
    checkInRange(m, body, q, fmt::format("--q: '{}'", kv));
  }
  label += " with --q";
  return q;
}

void printTree(const Model& m, int body, int depth) {
  const Body& b = m.body(body);
  std::string line = fmt::format("{:{}}{}", "", 2 * depth + 2, b.name);
  if (body == 0) {
    line += fmt::format("  [world, {:.3f} kg]", b.inertia.mass());
  } else if (b.jointType == JointType::FreeFlyer) {
    line += fmt::format("  [free flyer, {:.3f} kg]", b.inertia.mass());
  } else {
    const int iv = b.idxV;
    line +=
        fmt::format("  <- {} ({}{}), {:.3f} kg", b.jointName, jointTypeName(b.jointType),
                    b.jointType == JointType::Revolute || b.jointType == JointType::Prismatic
                        ? fmt::format(" [{:.3f} {:.3f} {:.3f}]", b.axis.x(), b.axis.y(), b.axis.z())
                        : "",
                    b.inertia.mass());
    if (!b.continuous)
      line += fmt::format(", q in [{:.3f}, {:.3f}]", m.lowerPositionLimit()[b.idxQ],
                          m.upperPositionLimit()[b.idxQ]);
    else
      line += ", continuous";
    line += fmt::format(", |qd| <= {:.3g}, |tau| <= {:.4g}", m.velocityLimit()[iv],
                        m.effortLimit()[iv]);
  }
  std::cout << line << "\n";
  for (const Frame& f : m.frames())
    if (f.body == body && f.kind == FrameKind::Link && f.name != b.name)
      std::cout << fmt::format("{:{}}+ {} (fixed)\n", "", 2 * depth + 4, f.name);
  for (int c = 1; c < m.numBodies(); ++c)
    if (m.body(c).parent == body && c != body) printTree(m, c, depth + 1);
}

int selfCheck(const Model& m, int states) {
  Data d(m), fd(m);
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 1);
  double asym = 0, minEig = std::numeric_limits<double>::infinity(), idErr = 0, jacErr = 0,
         comErr = 0;
  Matrix6Xd J(6, m.nv());
  const double h = 1e-6;
  for (int s = 0; s < states; ++s) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    const Eigen::VectorXd v = Eigen::VectorXd::NullaryExpr(m.nv(), [&] { return g(rng); });
    const Eigen::VectorXd a = Eigen::VectorXd::NullaryExpr(m.nv(), [&] { return g(rng); });
    const Eigen::MatrixXd M = crba(m, d, q);
    asym = std::max(asym, (M - M.transpose()).cwiseAbs().maxCoeff());
    minEig = std::min(minEig,
                      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff());
    const Eigen::VectorXd nle = nonLinearEffects(m, d, q, v);
    const Eigen::VectorXd tau = rnea(m, d, q, v, a);
    idErr = std::max(idErr, (tau - M * a - nle).norm() / std::max(1.0, tau.norm()));
    computeJointJacobians(m, d, q);
    const Matrix3Xd Jc = jacobianCenterOfMass(m, d, q);
    for (int k = 0; k < m.nv(); ++k) {
      Eigen::VectorXd dv = Eigen::VectorXd::Zero(m.nv());
      dv[k] = h;
      const Eigen::VectorXd qp = integrate(m, q, dv), qm = integrate(m, q, -dv);
      const Eigen::Vector3d cp = centerOfMass(m, fd, qp), cm = centerOfMass(m, fd, qm);
      comErr = std::max(comErr, (Jc.col(k) - (cp - cm) / (2 * h)).cwiseAbs().maxCoeff());
      forwardKinematics(m, fd, qp);
      updateFramePlacements(m, fd);
      std::vector<SE3> plus;
      for (int f = 0; f < static_cast<int>(m.frames().size()); ++f)
        plus.push_back(fd.framePlacement(f));
      forwardKinematics(m, fd, qm);
      updateFramePlacements(m, fd);
      for (int f = 0; f < static_cast<int>(m.frames().size()); ++f) {
        frameJacobian(m, d, f, ReferenceFrame::LocalWorldAligned, J);
        const SE3& mm = fd.framePlacement(f);
        Vector6d col;
        col << (plus[static_cast<std::size_t>(f)].translation() - mm.translation()) / (2 * h),
            log3(plus[static_cast<std::size_t>(f)].rotation() * mm.rotation().transpose()) /
                (2 * h);
        jacErr = std::max(jacErr, (J.col(k) - col).cwiseAbs().maxCoeff());
      }
    }
  }
  struct Row {
    const char* what;
    double value, limit;
    bool below;
  } rows[] = {
      {"mass matrix asymmetry (max |M - Mt|)", asym, 1e-9, true},
      {"mass matrix smallest eigenvalue", minEig, 0.0, false},
      {"inverse dynamics vs M a + N (relative)", idErr, 1e-9, true},
      {"frame Jacobians vs finite differences", jacErr, 1e-6, true},
      {"CoM Jacobian vs finite differences", comErr, 1e-6, true},
  };
  bool ok = true;
  std::cout << fmt::format("dynamics self-check at {} random states:\n", states);
  for (const Row& r : rows) {
    const bool pass = r.below ? r.value <= r.limit : r.value > r.limit;
    ok = ok && pass;
    std::cout << fmt::format("  {:<42} {:11.3e}  ({} {:.0e})  {}\n", r.what, r.value,
                             r.below ? "<=" : ">", r.limit, pass ? "ok" : "FAILED");
  }
  std::cout << (ok ? "self-check passed\n" : "self-check FAILED\n");
  return ok ? kExitSuccess : kExitFailure;
}

nlohmann::json toJson(const Model& m, const Data& d, const Eigen::VectorXd& q,
                      const std::string& label) {
  using nlohmann::json;
  auto vec = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
  auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  json j;
  j["name"] = m.name();
  j["file"] = m.sourceFile();
  j["floating_base"] = m.hasFloatingBase();
  j["nq"] = m.nq();
  j["nv"] = m.nv();
  j["total_mass"] = m.totalMass();
  j["warnings"] = m.loadWarnings();
  j["configuration"] = label;
  j["q"] = std::vector<double>(q.data(), q.data() + q.size());
  j["com"] = vec(d.com());
  json joints = json::array();
  for (int b = 1; b < m.numBodies(); ++b) {
    const Body& body = m.body(b);
    json jj{{"name", body.jointName},  {"type", jointTypeName(body.jointType)},
            {"child_link", body.name}, {"parent_link", m.body(body.parent).name},
            {"axis", vec(body.axis)},  {"idx_q", body.idxQ},
            {"idx_v", body.idxV},      {"mass", body.inertia.mass()}};
    if (body.nv == 1) {
      jj["lower"] = num(m.lowerPositionLimit()[body.idxQ]);
      jj["upper"] = num(m.upperPositionLimit()[body.idxQ]);
      jj["velocity"] = num(m.velocityLimit()[body.idxV]);
      jj["effort"] = num(m.effortLimit()[body.idxV]);
    }
    joints.push_back(jj);
  }
  j["joints"] = joints;
  json links = json::array();
  for (int f = 0; f < static_cast<int>(m.frames().size()); ++f) {
    const Frame& fr = m.frame(f);
    if (fr.kind != FrameKind::Link) continue;
    const SE3& M = d.framePlacement(f);
    links.push_back({{"name", fr.name},
                     {"body", m.body(fr.body).name},
                     {"xyz", vec(M.translation())},
                     {"rpy", vec(matrixToRpy(M.rotation()))}});
  }
  j["links"] = links;
  json surfaces = json::array();
  for (const Surface& s : m.surfaces()) {
    const SE3& M = d.framePlacement(s.frame);
    surfaces.push_back({{"name", s.name},
                        {"link", s.link},
                        {"shape", s.shape == Surface::Shape::Planar ? "planar" : "points"},
                        {"points", s.points.size()},
                        {"xyz", vec(M.translation())},
                        {"normal", vec(M.rotation().col(2))}});
  }
  j["surfaces"] = surfaces;
  return j;
}

int run(const ModelOptions& o) {
  std::string label;
  const Model m = load(o, &label);
  for (const std::string& w : m.loadWarnings()) std::cerr << "mrqp model: warning: " << w << "\n";
  const Eigen::VectorXd q = configuration(m, o, label);
#if MRQP_HAVE_SIM
  if (o.proposeSurfaces) {
    std::cout << surfacesYaml(
        proposeSurfaces(m, q),
        fmt::format(
            "# Contact surfaces of {} proposed by `mrqp model --propose-surfaces` at '{}'\n"
            "# from its collision geometry (meshes as their bounds, as the simulators\n"
            "# collide them); each surface frame's z axis is the outward normal. Review\n"
            "# them (docs/robots.md): a hand's face is the one that stands out most toward\n"
            "# the midline, which is not always the one meant to touch.\n",
            m.name(), label));
    return kExitSuccess;
  }
#endif
  Data d(m);
  centerOfMass(m, d, q);
  updateFramePlacements(m, d);
  if (o.json) {
    std::cout << toJson(m, d, q, label).dump(2) << "\n";
    return o.selfCheck ? selfCheck(m, o.states) : kExitSuccess;
  }
  int fixedLinks = 0;
  for (const Frame& f : m.frames())
    if (f.kind == FrameKind::Link && f.name != m.body(f.body).name) ++fixedLinks;
  std::cout << fmt::format("model '{}' from {}\n", m.name(), m.sourceFile());
  std::cout << fmt::format(
      "  base: {}; nq {}, nv {} ({} actuated); {} bodies, {} fixed links merged, "
      "{} surfaces, {} visuals, {} collision shapes\n",
      m.hasFloatingBase() ? "floating (free flyer)" : "fixed", m.nq(), m.nv(),
      m.nv() - m.firstActuatedDof(), m.numBodies() - 1, fixedLinks, m.surfaces().size(),
      m.visuals().size(), m.collisions().size());
  std::cout << fmt::format("  total mass {:.3f} kg; CoM ({:.4f}, {:.4f}, {:.4f}) m at '{}'\n",
                           m.totalMass(), d.com().x(), d.com().y(), d.com().z(), label);
  std::cout << "kinematic tree (joint, type, mass of the body, limits: rad or m, rad/s or m/s, N m "
               "or N):\n";
  printTree(m, 0, 0);
  if (!m.surfaces().empty()) {
    std::cout << "surfaces (origin and outward normal in the world):\n";
    for (const Surface& s : m.surfaces()) {
      const SE3& M = d.framePlacement(s.frame);
      std::cout << fmt::format(
          "  {:<14} on {:<16} {:<7} {} points  at ({:.4f}, {:.4f}, {:.4f})  normal ({:.3f}, "
          "{:.3f}, {:.3f})\n",
          s.name, s.link, s.shape == Surface::Shape::Planar ? "planar" : "points", s.points.size(),
          M.translation().x(), M.translation().y(), M.translation().z(), M.rotation()(0, 2),
          M.rotation()(1, 2), M.rotation()(2, 2));
    }
  }
  if (!m.postures().empty()) {
    std::cout << "postures:";
    for (const auto& [name, joints] : m.postures())
      std::cout << fmt::format(" {} ({} joints)", name, joints.size());
    std::cout << "\n";
  }
  std::cout << fmt::format("link placements at '{}' (world xyz in m, rpy in rad):\n", label);
  for (int f = 0; f < static_cast<int>(m.frames().size()); ++f) {
    const Frame& fr = m.frame(f);
    if (fr.kind != FrameKind::Link) continue;
    const SE3& M = d.framePlacement(f);
    const Eigen::Vector3d r = matrixToRpy(M.rotation());
    std::cout << fmt::format(
        "  {:<18} xyz ({:8.4f}, {:8.4f}, {:8.4f})  rpy ({:7.4f}, {:7.4f}, {:7.4f})\n", fr.name,
        M.translation().x(), M.translation().y(), M.translation().z(), r.x(), r.y(), r.z());
  }
  return o.selfCheck ? selfCheck(m, o.states) : kExitSuccess;
}

}  // namespace

namespace {

void addModelCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<ModelOptions>();
  CLI::App* cmd = app.add_subcommand(
      "model",
      "Load a URDF (or a robot module .yaml) and print its tree, limits, mass, CoM and "
      "link placements");
  cmd->add_option("file", o->file,
                  "URDF file, or robot module YAML (e.g. models/mrqp_humanoid/robot.yaml)")
      ->required();
  cmd->add_option("--package-path", o->packagePaths,
                  "Folder searched for package://NAME/... mesh URIs (repeatable; ROS_PACKAGE_PATH "
                  "is also used)");
  cmd->add_option("--q", o->q,
                  "Configuration: nq numbers, or JOINT=VALUE pairs applied to the neutral (or "
                  "--posture) configuration");
  cmd->add_option("--posture", o->posture, "Named posture of a robot module (e.g. half_sitting)");
  cmd->add_flag("--json", o->json, "Print JSON instead of text");
#if MRQP_HAVE_SIM
  cmd->add_flag("--propose-surfaces", o->proposeSurfaces,
                "Print a surfaces YAML proposed from the collision geometry (soles: the lowest "
                "faces of the feet; palms: the hands' faces toward the midline) at the posture");
#endif
  cmd->add_flag("--strict", o->strict,
                "Refuse what is otherwise loaded with a warning (an inertia off the triangle "
                "inequality by CAD rounding)");
  cmd->add_flag("--self-check", o->selfCheck,
                "Also check the dynamics at random states (M SPD, RNEA = M a + N, Jacobians vs "
                "finite differences)");
  cmd->add_option("--states", o->states, "Random states for --self-check")
      ->check(CLI::PositiveNumber);
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(10, addModelCommand);

}  // namespace mrqp::app
