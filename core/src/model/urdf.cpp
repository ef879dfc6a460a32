#include "mrqp/model/urdf.hpp"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "../xml_depth.hpp"
#include "mrqp/config/config.hpp"
#include "mrqp/config/search_path.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/data.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

// urdfdom reports problems through console_bridge; collect them for the exception text.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages_.push_back(text);
  }
  std::string joined() const {
    std::string out;
    for (const auto& m : messages_) out += (out.empty() ? "" : "; ") + m;
    return out;
  }

 private:
  std::vector<std::string> messages_;
};

std::mutex& consoleMutex() {
  static std::mutex m;
  return m;
}

// Line numbers of <link> and <joint> elements by name, for located messages (urdfdom
// itself reports none).
struct XmlIndex {
  std::map<std::string, int> linkRow, jointRow;
  bool unnamed = false;  // <robot> without a name (xacro output often is)
};

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    if (!fs::exists(file)) throw ModelError(fmt::format("{}: no such file", file.string()));
    throw ModelError(fmt::format("{}: cannot read the file", file.string()));
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string attr(const TiXmlElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? v : "";
}

// urdfdom reads "nan" and "inf" as numbers (or as 0, depending on the field): a link's mass and
// inertia must be finite numbers, said with the text that was written.
void checkInertial(const fs::path& file, const TiXmlElement* link) {
  const TiXmlElement* inertial = link->FirstChildElement("inertial");
  if (!inertial) return;
  auto check = [&](const TiXmlElement* e, const char* key) {
    const char* text = e ? e->Attribute(key) : nullptr;
    if (!text) return;
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    while (end && std::isspace(static_cast<unsigned char>(*end))) ++end;
    if (end == text || (end && *end) || !std::isfinite(v))
      throw ModelError(fmt::format("{}:{}: link '{}': <{} {}=\"{}\"> is not a finite number",
                                   file.string(), e->Row(), attr(link, "name"), e->Value(), key,
                                   text));
  };
  check(inertial->FirstChildElement("mass"), "value");
  for (const char* key : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
    check(inertial->FirstChildElement("inertia"), key);
}

// The longest chain of links from the root. A humanoid is ~15 deep, a snake robot ~100; the
// tree walks below recurse once per level.
constexpr int kMaxTreeDepth = 1024;

// Refuses a chain of links deeper than kMaxTreeDepth, naming its deepest link.
void checkTreeDepth(const fs::path& file, const TiXmlElement* robot) {
  std::map<std::string, std::string> parentOf;
  std::map<std::string, int> rowOf;
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    const TiXmlElement* p = e->FirstChildElement("parent");
    const TiXmlElement* c = e->FirstChildElement("child");
    if (!p || !c) continue;  // urdfdom names the missing element
    parentOf[attr(c, "link")] = attr(p, "link");
    rowOf[attr(c, "link")] = e->Row();
  }
  std::map<std::string, int> depthOf;  // memo: each link is walked once
  for (const auto& [link, row] : rowOf) {
    std::vector<std::string> path;
    std::string at = link;
    int base = 0;
    while (true) {
      if (auto d = depthOf.find(at); d != depthOf.end()) {
        base = d->second;
        break;
      }
      auto p = parentOf.find(at);
      if (p == parentOf.end() || path.size() > parentOf.size()) break;  // root, or a loop
      path.push_back(at);
      at = p->second;
    }
    for (auto it = path.rbegin(); it != path.rend(); ++it) depthOf[*it] = ++base;
    if (base > kMaxTreeDepth)
      throw ModelError(fmt::format(
          "{}:{}: link '{}' is {} joints below the root; mrqp loads trees up to {} deep",
          file.string(), row, link, base, kMaxTreeDepth));
  }
}

XmlIndex checkXml(const fs::path& file, const std::string& text) {
  int deepLine = 0;
  if (detail::xmlNestingDepth(text, detail::kMaxXmlDepth, deepLine) > detail::kMaxXmlDepth)
    throw ModelError(fmt::format("{}:{}: XML elements nested more than {} levels deep",
                                 file.string(), deepLine, detail::kMaxXmlDepth));
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error())
    throw ModelError(fmt::format("{}:{}:{}: XML syntax error: {}", file.string(), doc.ErrorRow(),
                                 doc.ErrorCol(), doc.ErrorDesc()));
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot)
    throw ModelError(
        fmt::format("{}: not a URDF: the root element must be <robot>", file.string()));
  checkTreeDepth(file, robot);
  XmlIndex idx;
  idx.unnamed = attr(robot, "name").empty();
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e;
       e = e->NextSiblingElement("link")) {
    idx.linkRow[attr(e, "name")] = e->Row();
    checkInertial(file, e);
  }
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    const std::string name = attr(e, "name"), type = attr(e, "type");
    idx.jointRow[name] = e->Row();
    if (type == "revolute" || type == "prismatic") {
      const TiXmlElement* lim = e->FirstChildElement("limit");
      if (!lim)
        throw ModelError(fmt::format(
            "{}:{}: joint '{}': a {} joint needs a <limit> element (lower, upper, effort, "
            "velocity)",
            file.string(), e->Row(), name, type));
      for (const char* key : {"effort", "velocity"})
        if (!lim->Attribute(key))
          throw ModelError(fmt::format("{}:{}: joint '{}': <limit> lacks the '{}' attribute",
                                       file.string(), lim->Row(), name, key));
    } else if (type == "floating" || type == "planar") {
      throw ModelError(fmt::format(
          "{}:{}: joint '{}': '{}' joints are not supported (the loader chooses the floating "
          "base itself; remove the joint)",
          file.string(), e->Row(), name, type));
    }
  }
  return idx;
}

std::string where(const fs::path& file, const std::map<std::string, int>& rows,
                  const std::string& name) {
  auto it = rows.find(name);
  return it == rows.end() ? file.string() : fmt::format("{}:{}", file.string(), it->second);
}

SE3 toSE3(const urdf::Pose& p) {
  Eigen::Quaterniond quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return SE3(quat.normalized().toRotationMatrix(),
             Eigen::Vector3d(p.position.x, p.position.y, p.position.z));
}

// What the loader carries through the tree: the file, its line index, the options and what
// it has to say about accepted but doubtful input.
struct LoadContext {
  const fs::path& file;
  const XmlIndex& idx;
  const UrdfOptions& opt;
  std::vector<std::string> warnings;
  std::set<std::string> movedPackages;  // packages found by the rest of their path (said once)
  std::map<std::string, std::string> offLinks;  // link -> what is wrong with its inertia
};

// What is wrong with a rotational inertia as a rigid body's, "" when nothing: an indefinite
// matrix beyond rounding, or principal moments off the triangle inequality (`shortfall`: by
// how much the two smaller ones miss the largest, relative to it).
std::string inertiaDefect(const Eigen::Matrix3d& I, double& shortfall, bool& indefinite) {
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  // Rounding: relative to the largest moment, and 1e-12 kg m2 (a gram at a millimetre) below
  // which every moment is noise (e.g. -1.4e-20 on a link exported with zero inertia).
  const double tol = 1e-9 * ev.cwiseAbs().maxCoeff() + 1e-12;
  shortfall = 0;
  indefinite = ev[0] < -tol;
  if (indefinite)
    return fmt::format(
        "inertia is not positive semi-definite (principal moments {:.6g}, {:.6g}, "
        "{:.6g})",
        ev[0], ev[1], ev[2]);
  if (ev[0] + ev[1] >= ev[2] - tol) return "";
  shortfall = 1 - (ev[0] + ev[1]) / ev[2];
  return fmt::format(
      "inertia violates the triangle inequality (principal moments {:.6g} + {:.6g} < {:.6g}, "
      "{:.0f} % short)",
      ev[0], ev[1], ev[2], 100 * shortfall);
}

Inertia toInertia(LoadContext& ctx, const urdf::Link& link) {
  if (!link.inertial) return Inertia::zero();
  const urdf::Inertial& in = *link.inertial;
  if (in.mass < 0)
    throw ModelError(fmt::format("{}: link '{}': <inertial> mass must not be negative, got {}",
                                 where(ctx.file, ctx.idx.linkRow, link.name), link.name, in.mass));
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  // A massless link (a sensor or tool frame) with no rotational inertia is a frame.
  if (in.mass == 0 && I.isZero(0)) return Inertia::zero();
  double shortfall = 0;
  bool indefinite = false;
  if (std::string d = inertiaDefect(I, shortfall, indefinite); !d.empty())
    ctx.offLinks[link.name] = std::move(d);  // judged on its body (checkBodyInertias)
  const SE3 o = toSE3(in.origin);
  return Inertia(in.mass, o.translation(), o.rotation() * I * o.rotation().transpose());
}

// The dynamics see bodies (links on fixed joints merged), so a link's inertia is judged on
// its body: a sensor link's placeholder inertia (0.001, 0.001, 0.01) fixed to a valid base is
// a warning; a body that is indefinite, or off the triangle inequality by more than
// UrdfOptions::inertiaTolerance (CAD rounding), is refused, and strict loading refuses both.
void checkBodyInertias(LoadContext& ctx, const Model& model) {
  std::map<int, std::vector<std::string>> offByBody;
  for (const Frame& f : model.frames())
    if (f.kind == FrameKind::Link && ctx.offLinks.count(f.name))
      offByBody[f.body].push_back(f.name);
  for (const auto& [body, links] : offByBody) {
    const Body& b = model.body(body);
    double shortfall = 0;
    bool indefinite = false;
    const std::string defect = inertiaDefect(b.inertia.inertiaAboutCom(), shortfall, indefinite);
    for (const std::string& l : links) {
      const std::string what = fmt::format("{}: link '{}': {}", where(ctx.file, ctx.idx.linkRow, l),
                                           l, ctx.offLinks.at(l));
      if (ctx.opt.strict)
        throw ModelError(what + "; no rigid body has such an inertia (refused: strict loading)");
      if (indefinite)
        throw ModelError(fmt::format(
            "{}; no rigid body has such an inertia{}", what,
            l == b.name ? "" : fmt::format(" (nor body '{}', which it is fixed to)", b.name)));
      if (defect.empty())
        ctx.warnings.push_back(
            fmt::format("{}; {} a valid rigid body: loaded as given", what,
                        l == b.name ? "with the links fixed to it, it is"
                                    : fmt::format("body '{}', which it is fixed to, is", b.name)));
      else if (shortfall > ctx.opt.inertiaTolerance)
        throw ModelError(fmt::format(
            "{}; no rigid body has such an inertia, and its body '{}' is {:.0f} % short, beyond "
            "the {:.0f} % accepted for CAD rounding",
            what, b.name, 100 * shortfall, 100 * ctx.opt.inertiaTolerance));
      else
        ctx.warnings.push_back(fmt::format("{}; loaded as given (CAD rounding?)", what));
    }
  }
}

std::vector<fs::path> packageSearchPath(const fs::path& urdf, const UrdfOptions& opt) {
  std::vector<fs::path> dirs = opt.packagePaths;
  if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t c = s.find(':', start);
      std::string part = s.substr(start, c == std::string::npos ? std::string::npos : c - start);
      if (!part.empty()) dirs.emplace_back(part);
      if (c == std::string::npos) break;
      start = c + 1;
    }
  }
  // Last resort: the URDF's ancestors, so a package folder holding its own urdf/ works.
  for (fs::path p = fs::absolute(urdf).parent_path(); !p.empty() && p != p.root_path();
       p = p.parent_path())
    dirs.push_back(p);
  return dirs;
}

// A mesh URI's file: `package://NAME/SUB` in a folder NAME of the package search path (or
// the folder itself when it is NAME), else -- a package copied without its outer folders,
// e.g. example-robot-data's `robots/talos_data/...` kept as `talos_data/...` -- SUB with its
// leading folders dropped one by one (at least a folder and the file kept); `file://` and
// relative paths from the URDF's folder. Every candidate tried goes to `searched`.
std::string resolveMesh(LoadContext& ctx, const std::string& uri, std::vector<fs::path>* searched) {
  const std::string pkg = "package://", file = "file://";
  auto found = [&](const fs::path& cand) {
    if (searched) searched->push_back(cand);
    return fs::exists(cand);
  };
  if (uri.rfind(pkg, 0) == 0) {
    const std::string rest = uri.substr(pkg.size());
    const std::size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const fs::path sub = slash == std::string::npos ? "" : rest.substr(slash + 1);
    const std::vector<fs::path> dirs = packageSearchPath(ctx.file, ctx.opt);
    for (const fs::path& d : dirs) {
      if (found(d / name / sub)) return (d / name / sub).string();
      if (d.filename() == name && found(d / sub)) return (d / sub).string();
    }
    std::vector<fs::path> parts(sub.begin(), sub.end());
    for (std::size_t k = 1; k + 2 <= parts.size(); ++k) {
      fs::path tail;
      for (std::size_t i = k; i < parts.size(); ++i) tail /= parts[i];
      for (const fs::path& d : dirs)
        if (found(d / tail)) {
          if (ctx.movedPackages.insert(name).second)
            ctx.warnings.push_back(fmt::format(
                "{}: package '{}' not found on the package path; its meshes are taken by the "
                "rest of their path (e.g. {})",
                ctx.file.string(), name, (d / tail).string()));
          return (d / tail).string();
        }
    }
    return "";
  }
  fs::path p = uri.rfind(file, 0) == 0 ? fs::path(uri.substr(file.size())) : fs::path(uri);
  if (p.is_relative()) p = fs::absolute(ctx.file).parent_path() / p;
  return found(p) ? p.string() : "";
}

Geometry toGeometry(LoadContext& ctx, const urdf::Link& link, const urdf::Geometry& g,
                    const urdf::Pose& origin, const char* what) {
  Geometry out;
  out.link = link.name;
  out.origin = toSE3(origin);
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      out.shape = Geometry::Shape::Box;
      out.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      out.shape = Geometry::Shape::Cylinder;
      out.radius = c.radius;
      out.length = c.length;
      break;
    }
    case urdf::Geometry::SPHERE: {
      out.shape = Geometry::Shape::Sphere;
      out.radius = static_cast<const urdf::Sphere&>(g).radius;
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      out.shape = Geometry::Shape::Mesh;
      out.meshUri = m.filename;
      out.scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
      std::vector<fs::path> searched;
      out.meshFile = resolveMesh(ctx, m.filename, &searched);
      if (out.meshFile.empty() && ctx.opt.requireMeshes) {
        std::string list;
        for (std::size_t i = 0; i < searched.size() && i < 6; ++i)
          list += (i ? ", " : "") + searched[i].string();
        throw ModelError(fmt::format("{}: link '{}': {} mesh '{}' not found (looked at: {}{})",
                                     where(ctx.file, ctx.idx.linkRow, link.name), link.name, what,
                                     m.filename, list, searched.size() > 6 ? ", ..." : ""));
      }
      break;
    }
  }
  return out;
}

JointSpec toJointSpec(const urdf::Joint& j) {
  JointSpec s;
  s.name = j.name;
  s.origin = toSE3(j.parent_to_joint_origin_transform);
  s.axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
      s.kind = JointKind::Revolute;
      break;
    case urdf::Joint::CONTINUOUS:
      s.kind = JointKind::Continuous;
      break;
    case urdf::Joint::PRISMATIC:
      s.kind = JointKind::Prismatic;
      break;
    default:
      s.kind = JointKind::Fixed;
      break;
  }
  if (j.limits) {
    if (s.kind != JointKind::Continuous) {
      s.lower = j.limits->lower;
      s.upper = j.limits->upper;
    }
    if (j.limits->velocity > 0) s.velocity = j.limits->velocity;
    if (j.limits->effort > 0) s.effort = j.limits->effort;
  }
  if (j.dynamics) s.damping = j.dynamics->damping;
  return s;
}

void addGeometry(LoadContext& ctx, const urdf::ModelInterface& urdfModel, const urdf::Link& link,
                 ModelBuilder& builder) {
  for (const auto& v : link.visual_array) {
    if (!v || !v->geometry) continue;
    Geometry g = toGeometry(ctx, link, *v->geometry, v->origin, "visual");
    urdf::MaterialSharedPtr mat = v->material;
    if (!mat && !v->material_name.empty()) mat = urdfModel.getMaterial(v->material_name);
    if (mat) {
      g.rgba = Eigen::Vector4d(mat->color.r, mat->color.g, mat->color.b, mat->color.a);
      g.hasColor = true;
    }
    builder.addVisual(std::move(g));
  }
  for (const auto& c : link.collision_array) {
    if (!c || !c->geometry) continue;
    builder.addCollision(toGeometry(ctx, link, *c->geometry, c->origin, "collision"));
  }
}

void addSubtree(LoadContext& ctx, const urdf::ModelInterface& urdfModel, const urdf::Link& link,
                ModelBuilder& builder) {
  // urdfdom keeps children sorted by name; the file's order is the author's (HRP-4 order).
  std::vector<urdf::LinkSharedPtr> children = link.child_links;
  auto row = [&](const urdf::LinkSharedPtr& l) {
    auto it = ctx.idx.jointRow.find(l->parent_joint->name);
    return it == ctx.idx.jointRow.end() ? 0 : it->second;
  };
  std::stable_sort(children.begin(), children.end(),
                   [&](const auto& a, const auto& b) { return row(a) < row(b); });
  for (const auto& child : children) {
    const urdf::Joint& j = *child->parent_joint;
    const std::string loc = where(ctx.file, ctx.idx.jointRow, j.name);
    JointSpec spec = toJointSpec(j);
    if (spec.kind != JointKind::Fixed && spec.kind != JointKind::Continuous &&
        !(spec.lower <= spec.upper))
      throw ModelError(fmt::format("{}: joint '{}': lower limit {} is above upper limit {}", loc,
                                   j.name, spec.lower, spec.upper));
    if (spec.kind != JointKind::Fixed && !(spec.axis.allFinite() && spec.axis.norm() > 1e-12))
      throw ModelError(
          fmt::format("{}: joint '{}': <axis xyz> must be a non-zero direction, got "
                      "({} {} {})",
                      loc, j.name, spec.axis.x(), spec.axis.y(), spec.axis.z()));
    builder.addLink(child->name, link.name, spec, toInertia(ctx, *child));
    addGeometry(ctx, urdfModel, *child, builder);
    addSubtree(ctx, urdfModel, *child, builder);
  }
}

// A joint that moves nothing with mass or inertia (its subtree massless, or all of its mass on
// its axis) makes the mass matrix singular: forward dynamics and the QP's dynamics fail.
// Checked through the mass matrix's diagonal at the neutral configuration.
void checkMovedInertia(const LoadContext& ctx, const Model& model) {
  Data data(model);
  const Eigen::MatrixXd& M = crba(model, data, model.neutralConfiguration());
  const double scale = std::max(1.0, M.diagonal().cwiseAbs().maxCoeff());
  for (int iv = 0; iv < model.nv(); ++iv) {
    if (M(iv, iv) > 1e-12 * scale) continue;
    const Body& b = model.body(model.dofBody(iv));
    if (b.jointType == JointType::FreeFlyer)
      throw ModelError(
          fmt::format("{}: the robot has no mass: a floating base needs links with <inertial>",
                      ctx.file.string()));
    throw ModelError(fmt::format(
        "{}: joint '{}' moves nothing with mass or inertia (the links below it are massless): "
        "the mass matrix is singular; give a link below it an <inertial>, or make it fixed",
        where(ctx.file, ctx.idx.jointRow, b.jointName), b.jointName));
  }
}

// urdfdom refuses a <robot> without a name; the file's stem names it.
std::string namedAfterTheFile(const fs::path& file, const std::string& text) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  doc.FirstChildElement("robot")->SetAttribute("name", file.stem().string());
  TiXmlPrinter printer;
  doc.Accept(&printer);
  return printer.CStr();
}

}  // namespace

Model loadUrdf(const fs::path& file, const UrdfOptions& options) {
  std::string text = readFile(file);
  const XmlIndex idx = checkXml(file, text);
  std::vector<std::string> early;
  if (idx.unnamed) {
    text = namedAfterTheFile(file, text);
    early.push_back(fmt::format("{}: <robot> has no name; named '{}' after the file", file.string(),
                                file.stem().string()));
  }
  urdf::ModelInterfaceSharedPtr urdfModel;
  {
    std::lock_guard<std::mutex> lock(consoleMutex());
    CaptureHandler capture;
    console_bridge::useOutputHandler(&capture);
    urdfModel = urdf::parseURDF(text);
    console_bridge::restorePreviousOutputHandler();
    if (!urdfModel)
      throw ModelError(
          fmt::format("{}: invalid URDF: {}", file.string(),
                      capture.joined().empty() ? "urdfdom rejected it" : capture.joined()));
  }
  urdf::LinkConstSharedPtr root = urdfModel->getRoot();
  if (!root) throw ModelError(fmt::format("{}: URDF has no root link", file.string()));

  bool floating = options.base == BaseKind::Floating;
  if (options.base == BaseKind::Auto) floating = !(root->name == "world" && !root->inertial);
  LoadContext ctx{file, idx, options, std::move(early), {}, {}};
  ModelBuilder builder(urdfModel->getName());
  builder.setSourceFile(fs::absolute(file).string());
  builder.setRoot(root->name, toInertia(ctx, *root), floating);
  addGeometry(ctx, *urdfModel, *root, builder);
  addSubtree(ctx, *urdfModel, *root, builder);

  fs::path surfaces = options.surfacesFile;
  if (surfaces.empty()) {
    const std::string name = file.stem().string() + ".surfaces.yaml";
    const fs::path dir = fs::absolute(file).parent_path();
    for (const fs::path& cand : {dir / name, dir.parent_path() / name})
      if (fs::exists(cand)) {
        surfaces = cand;
        break;
      }
  }
  if (!surfaces.empty()) loadSurfaces(surfaces, builder);
  // The builder checks what no reader above does (e.g. a kinematic loop of fixed frames):
  // its errors name the model; the file is added so the user knows which one.
  Model model = [&] {
    try {
      return builder.build();
    } catch (const ModelError& e) {
      if (std::string_view(e.what()).find(file.string()) != std::string_view::npos) throw;
      throw ModelError(fmt::format("{}: {}", file.string(), e.what()));
    }
  }();
  checkMovedInertia(ctx, model);
  checkBodyInertias(ctx, model);
  if (!ctx.warnings.empty()) {
    // Said after build() (the bodies are judged there): rebuilt with the warnings.
    for (std::string& w : ctx.warnings) builder.addWarning(std::move(w));
    model = builder.build();
  }
  return model;
}

namespace {

SE3 parseOrigin(const ConfigNode& n) {
  if (!n.isDefined()) return SE3();
  n.checkKeys({"xyz", "rpy"});
  return SE3::fromRpyXyz(n.get<Eigen::Vector3d>("rpy", Eigen::Vector3d::Zero()),
                         n.get<Eigen::Vector3d>("xyz", Eigen::Vector3d::Zero()));
}

}  // namespace

void loadSurfaces(const fs::path& file, ModelBuilder& builder) {
  ConfigNode root;
  try {
    root = ConfigNode::loadFile(file);
  } catch (const ConfigError& e) {
    throw ModelError(e.what());
  }
  try {
    root.checkKeys({"surfaces"});
    for (const ConfigNode& s : root.required("surfaces").elements()) {
      s.checkKeys({"name", "link", "type", "origin", "size", "points"});
      Surface surf;
      surf.name = s.get<std::string>("name");
      surf.link = s.get<std::string>("link");
      if (!builder.hasLink(surf.link)) {
        std::string links;
        for (const auto& l : builder.linkNames()) links += (links.empty() ? "" : ", ") + l;
        s["link"].fail(fmt::format("surface '{}' is on unknown link '{}' (links: {})", surf.name,
                                   surf.link, links));
      }
      const std::string type = s.getChoice("type", {"planar", "points"});
      if (type == "planar") {
        surf.shape = Surface::Shape::Planar;
        surf.size = s.get<Eigen::Vector2d>("size");
        if (!(surf.size.x() > 0 && surf.size.y() > 0))
          s["size"].fail("expected two positive lengths [length, width]");
      } else {
        surf.shape = Surface::Shape::Points;
        for (const ConfigNode& p : s.required("points").elements())
          surf.points.push_back(p.as<Eigen::Vector3d>());
        if (surf.points.empty()) s["points"].fail("expected at least one point");
      }
      builder.addSurface(std::move(surf), parseOrigin(s["origin"]));
    }
  } catch (const ConfigError& e) {
    throw ModelError(e.what());
  }
}

Model loadRobotModule(const fs::path& file, RobotModule* moduleOut,
                      const std::vector<fs::path>& packagePaths) {
  UrdfOptions opt;
  opt.packagePaths = packagePaths;
  return loadRobotModule(file, opt, moduleOut);
}

namespace {

// The reference postures of an SRDF (MoveIt's `<group_state name=...><joint name= value=/>`,
// e.g. TALOS's half_sitting): one posture per group state, of the joints the model has with
// one coordinate. Joints it lacks (a full model's fingers in a reduced URDF) and the root's
// 7-number value are left out; a state naming none of the model's joints is an error.
std::map<std::string, std::map<std::string, double>> srdfPostures(const fs::path& srdf,
                                                                  const Model& model) {
  const std::string text = readFile(srdf);
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error())
    throw ModelError(fmt::format("{}:{}:{}: XML syntax error: {}", srdf.string(), doc.ErrorRow(),
                                 doc.ErrorCol(), doc.ErrorDesc()));
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw ModelError(fmt::format("{}: not an SRDF: no <robot>", srdf.string()));
  std::map<std::string, std::map<std::string, double>> out;
  for (const TiXmlElement* gs = robot->FirstChildElement("group_state"); gs;
       gs = gs->NextSiblingElement("group_state")) {
    std::map<std::string, double>& joints = out[attr(gs, "name")];
    for (const TiXmlElement* j = gs->FirstChildElement("joint"); j;
         j = j->NextSiblingElement("joint")) {
      const auto body = model.findJoint(attr(j, "name"));
      if (!body || model.body(*body).nq != 1) continue;
      const std::string v = attr(j, "value");
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || (end && *end) || !std::isfinite(x))
        throw ModelError(
            fmt::format("{}:{}: group_state '{}': joint '{}' value \"{}\" is not "
                        "a finite number",
                        srdf.string(), j->Row(), attr(gs, "name"), attr(j, "name"), v));
      joints[attr(j, "name")] = x;
    }
    if (joints.empty())
      throw ModelError(fmt::format("{}:{}: group_state '{}' names none of the joints of {}",
                                   srdf.string(), gs->Row(), attr(gs, "name"), model.name()));
  }
  return out;
}

}  // namespace

Model loadRobotModule(const fs::path& file, const UrdfOptions& options, RobotModule* moduleOut) {
  ConfigNode root;
  try {
    root = ConfigNode::loadFile(file);
    root.checkKeys({"name", "urdf", "surfaces", "srdf", "postures", "default_posture"});
  } catch (const ConfigError& e) {
    throw ModelError(e.what());
  }
  RobotModule mod;
  try {
    mod.name = root.get<std::string>("name");
    mod.urdf = root.resolvePath(root.get<std::string>("urdf"));
    if (root.has("surfaces")) mod.surfaces = root.resolvePath(root.get<std::string>("surfaces"));
    mod.defaultPosture = root.get<std::string>("default_posture", "");
  } catch (const ConfigError& e) {
    throw ModelError(e.what());
  }
  UrdfOptions opt = options;
  opt.surfacesFile = mod.surfaces;
  Model model = loadUrdf(mod.urdf, opt);
  // Postures are checked against the loaded joints; rebuild through a builder-free path.
  // The SRDF's reference postures first; the YAML's joints go over them.
  std::map<std::string, std::map<std::string, double>> postures;
  try {
    if (root.has("srdf"))
      postures = srdfPostures(root.resolvePath(root.get<std::string>("srdf")), model);
    ConfigNode p = root["postures"];
    for (const std::string& name : p.keys()) {
      ConfigNode joints = p[name];
      for (const std::string& j : joints.keys()) {
        if (!model.findJoint(j))
          joints[j].fail(fmt::format("posture '{}' names unknown joint '{}'", name, j));
        postures[name][j] = joints[j].as<double>();
      }
    }
    if (!mod.defaultPosture.empty() && !postures.count(mod.defaultPosture))
      root["default_posture"].fail(fmt::format("no posture named '{}'", mod.defaultPosture));
  } catch (const ConfigError& e) {
    throw ModelError(e.what());
  }
  model = model.withPostures(std::move(postures));
  if (moduleOut) *moduleOut = mod;
  return model;
}

fs::path defaultModelDirectory() {
  std::error_code ec;
  for (const fs::path& dir : modelSearchPath())
    if (fs::is_directory(dir, ec)) return dir;
  return "models";
}

}  // namespace mrqp
