#include "mrqp/model/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mrqp/error.hpp"

namespace mrqp {
namespace {

std::string joinNames(const std::vector<std::string>& names, std::size_t max = 40) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < max; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > max) out += fmt::format(", ... ({} more)", names.size() - max);
  return out;
}

JointType classifyAxis(JointKind kind, const Eigen::Vector3d& axis) {
  bool rev = kind != JointKind::Prismatic;
  const double tol = 1e-12;
  if ((axis - Eigen::Vector3d::UnitX()).norm() < tol)
    return rev ? JointType::RevoluteX : JointType::PrismaticX;
  if ((axis - Eigen::Vector3d::UnitY()).norm() < tol)
    return rev ? JointType::RevoluteY : JointType::PrismaticY;
  if ((axis - Eigen::Vector3d::UnitZ()).norm() < tol)
    return rev ? JointType::RevoluteZ : JointType::PrismaticZ;
  return rev ? JointType::Revolute : JointType::Prismatic;
}

}  // namespace

Model::Model() : gravity_(0, 0, -9.81) {
  Body universe;
  universe.name = "universe";
  bodies_.push_back(universe);
}

std::optional<int> Model::findBodyOfLink(std::string_view link) const {
  for (const Frame& f : frames_)
    if (f.kind == FrameKind::Link && f.name == link) return f.body;
  return std::nullopt;
}

std::optional<int> Model::findJoint(std::string_view joint) const {
  for (std::size_t i = 1; i < bodies_.size(); ++i)
    if (bodies_[i].jointName == joint) return static_cast<int>(i);
  return std::nullopt;
}

int Model::jointId(std::string_view joint) const {
  if (auto j = findJoint(joint)) return *j;
  std::vector<std::string> names;
  for (std::size_t i = 1; i < bodies_.size(); ++i) names.push_back(bodies_[i].jointName);
  throw ModelError(
      fmt::format("model '{}': no joint named '{}' (joints: {})", name_, joint, joinNames(names)));
}

std::optional<int> Model::findFrame(std::string_view name) const {
  for (std::size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

int Model::frameId(std::string_view name) const {
  if (auto f = findFrame(name)) return *f;
  std::vector<std::string> names;
  for (const Frame& f : frames_) names.push_back(f.name);
  throw ModelError(fmt::format("model '{}': no link or surface named '{}' (known: {})", name_, name,
                               joinNames(names)));
}

std::optional<int> Model::findSurface(std::string_view name) const {
  for (std::size_t i = 0; i < surfaces_.size(); ++i)
    if (surfaces_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

int Model::surfaceId(std::string_view name) const {
  if (auto s = findSurface(name)) return *s;
  std::vector<std::string> names;
  for (const Surface& s : surfaces_) names.push_back(s.name);
  throw ModelError(fmt::format("model '{}': no surface named '{}' (surfaces: {})", name_, name,
                               names.empty() ? "none" : joinNames(names)));
}

Eigen::VectorXd Model::postureConfiguration(std::string_view posture) const {
  auto it = postures_.find(std::string(posture));
  if (it == postures_.end()) {
    std::vector<std::string> names;
    for (const auto& [n, _] : postures_) names.push_back(n);
    throw ModelError(fmt::format("model '{}': no posture named '{}' (postures: {})", name_, posture,
                                 names.empty() ? "none" : joinNames(names)));
  }
  Eigen::VectorXd q = neutral_;
  for (const auto& [joint, value] : it->second) q[body(jointId(joint)).idxQ] = value;
  return q;
}

Model Model::placedAt(const SE3& placement) const {
  Model m = *this;
  if (floating_) {
    Eigen::Quaterniond quat(placement.rotation());
    m.neutral_.head<3>() = placement.translation();
    m.neutral_.segment<4>(3) = quat.coeffs();
  } else {
    // Fixed base: everything hanging from the universe moves, and so do the universe's frames.
    for (Body& b : m.bodies_)
      if (b.parent == 0) b.jointPlacement = placement * b.jointPlacement;
    for (Frame& f : m.frames_)
      if (f.body == 0) f.placement = placement * f.placement;
    m.bodies_[0].inertia = bodies_[0].inertia.transformedBy(placement);
  }
  m.basePlacement_ = placement * basePlacement_;
  return m;
}

Model Model::withPostures(std::map<std::string, std::map<std::string, double>> postures) const {
  for (const auto& [posture, joints] : postures)
    for (const auto& [joint, value] : joints)
      if (!findJoint(joint))
        throw ModelError(fmt::format("model '{}': posture '{}' names unknown joint '{}'", name_,
                                     posture, joint));
  Model m = *this;
  m.postures_ = std::move(postures);
  return m;
}

Model Model::withBodyInertia(int body, const Inertia& inertia) const {
  Model m = *this;
  m.setBodyInertia(body, inertia);
  return m;
}

void Model::setBodyInertia(int body, const Inertia& inertia) {
  if (body < 1 || body >= numBodies())
    throw ModelError(fmt::format("model '{}': no body {} to set the inertia of (1..{})", name_,
                                 body, numBodies() - 1));
  if (!(inertia.mass() >= 0) || !std::isfinite(inertia.mass()) || !inertia.com().allFinite() ||
      !inertia.inertiaAboutCom().allFinite())
    throw ModelError(fmt::format("model '{}': body '{}' given a non-finite or negative inertia",
                                 name_, bodies_[static_cast<std::size_t>(body)].name));
  Inertia& slot = bodies_[static_cast<std::size_t>(body)].inertia;
  totalMass_ += inertia.mass() - slot.mass();
  slot = inertia;
}

void Model::finalize() {
  nq_ = nv_ = 0;
  for (std::size_t i = 1; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    b.idxQ = nq_;
    b.idxV = nv_;
    nq_ += b.nq;
    nv_ += b.nv;
  }
  lowerPosition_.setConstant(nq_, -std::numeric_limits<double>::infinity());
  upperPosition_.setConstant(nq_, std::numeric_limits<double>::infinity());
  velocityLimit_.setConstant(nv_, std::numeric_limits<double>::infinity());
  effortLimit_.setConstant(nv_, std::numeric_limits<double>::infinity());
  damping_.setZero(nv_);
  dofBody_.assign(static_cast<std::size_t>(nv_), 0);
  dofNames_.assign(static_cast<std::size_t>(nv_), "");
  neutral_.setZero(nq_);
  supportDofs_.assign(bodies_.size(), {});
  totalMass_ = 0;
  for (std::size_t i = 0; i < bodies_.size(); ++i) totalMass_ += bodies_[i].inertia.mass();
  for (std::size_t i = 1; i < bodies_.size(); ++i) {
    const Body& b = bodies_[i];
    for (int k = 0; k < b.nv; ++k)
      dofBody_[static_cast<std::size_t>(b.idxV + k)] = static_cast<int>(i);
    if (b.jointType == JointType::FreeFlyer) {
      static const char* names[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
      for (int k = 0; k < 6; ++k)
        dofNames_[static_cast<std::size_t>(b.idxV + k)] =
            fmt::format("{}.{}", b.jointName, names[k]);
      neutral_.segment<4>(b.idxQ + 3) << 0, 0, 0, 1;
    } else {
      dofNames_[static_cast<std::size_t>(b.idxV)] = b.jointName;
    }
    std::vector<int>& sup = supportDofs_[i];
    sup = supportDofs_[static_cast<std::size_t>(b.parent)];
    for (int k = 0; k < b.nv; ++k) sup.push_back(b.idxV + k);
  }
}

ModelBuilder::ModelBuilder(std::string name) {
  model_.name_ = std::move(name);
}

ModelBuilder& ModelBuilder::setRoot(const std::string& link, const Inertia& inertia,
                                    bool floating) {
  if (hasRoot_) throw ModelError(fmt::format("model '{}': root set twice", model_.name_));
  hasRoot_ = true;
  model_.floating_ = floating;
  Frame f;
  f.name = link;
  f.link = link;
  if (floating) {
    Body b;
    b.name = link;
    b.jointName = "root";
    b.parent = 0;
    b.jointType = JointType::FreeFlyer;
    b.nq = 7;
    b.nv = 6;
    b.inertia = inertia;
    model_.bodies_.push_back(b);
    f.body = 1;
  } else {
    model_.bodies_[0].inertia = inertia;
    model_.bodies_[0].name = link;
    f.body = 0;
  }
  model_.frames_.push_back(f);
  return *this;
}

bool ModelBuilder::hasLink(const std::string& link) const {
  return model_.findBodyOfLink(link).has_value();
}

std::vector<std::string> ModelBuilder::linkNames() const {
  std::vector<std::string> names;
  for (const Frame& f : model_.frames_)
    if (f.kind == FrameKind::Link) names.push_back(f.name);
  return names;
}

ModelBuilder& ModelBuilder::addLink(const std::string& link, const std::string& parentLink,
                                    const JointSpec& joint, const Inertia& inertia) {
  if (!hasRoot_) throw ModelError(fmt::format("model '{}': addLink before setRoot", model_.name_));
  auto parentFrame = model_.findFrame(parentLink);
  if (!parentFrame ||
      model_.frames_[static_cast<std::size_t>(*parentFrame)].kind != FrameKind::Link)
    throw ModelError(fmt::format("model '{}': joint '{}': parent link '{}' does not exist",
                                 model_.name_, joint.name, parentLink));
  if (hasLink(link))
    throw ModelError(fmt::format("model '{}': link '{}' defined twice", model_.name_, link));
  const Frame pf = model_.frames_[static_cast<std::size_t>(*parentFrame)];
  Frame f;
  f.name = link;
  f.link = link;
  if (joint.kind == JointKind::Fixed) {
    // Merged into the parent's body: the link survives as a frame, its mass in the body.
    f.body = pf.body;
    f.placement = pf.placement * joint.origin;
    Body& b = model_.bodies_[static_cast<std::size_t>(pf.body)];
    // A massless link may still carry a rotational inertia (kept, as Pinocchio does).
    if (inertia.mass() > 0 || !inertia.inertiaAboutCom().isZero(0))
      b.inertia += inertia.transformedBy(f.placement);
  } else {
    double n = joint.axis.norm();
    if (!(n > 1e-9))
      throw ModelError(
          fmt::format("model '{}': joint '{}': axis has zero length", model_.name_, joint.name));
    Body b;
    b.name = link;
    b.jointName = joint.name;
    b.parent = pf.body;
    b.axis = joint.axis / n;
    b.jointType = classifyAxis(joint.kind, b.axis);
    b.jointPlacement = pf.placement * joint.origin;
    b.nq = b.nv = 1;
    b.continuous = joint.kind == JointKind::Continuous;
    b.inertia = inertia;
    model_.bodies_.push_back(b);
    f.body = static_cast<int>(model_.bodies_.size()) - 1;
    // Limits are placed at build(), once the configuration indices are known.
    limits_.push_back({f.body, joint});
  }
  model_.frames_.push_back(f);
  return *this;
}

ModelBuilder& ModelBuilder::addSurface(Surface s, const SE3& placement) {
  auto lf = model_.findFrame(s.link);
  if (!lf || model_.frames_[static_cast<std::size_t>(*lf)].kind != FrameKind::Link)
    throw ModelError(fmt::format("model '{}': surface '{}': unknown link '{}' (links: {})",
                                 model_.name_, s.name, s.link, joinNames(linkNames())));
  if (model_.findFrame(s.name))
    throw ModelError(
        fmt::format("model '{}': surface '{}': name already used by a link or "
                    "surface",
                    model_.name_, s.name));
  const Frame& parent = model_.frames_[static_cast<std::size_t>(*lf)];
  Frame f;
  f.name = s.name;
  f.link = s.link;
  f.body = parent.body;
  f.placement = parent.placement * placement;
  f.kind = FrameKind::Surface;
  if (s.shape == Surface::Shape::Planar) {
    double hx = s.size.x() / 2, hy = s.size.y() / 2;
    s.points = {{hx, hy, 0}, {-hx, hy, 0}, {-hx, -hy, 0}, {hx, -hy, 0}};
  }
  model_.frames_.push_back(f);
  s.frame = static_cast<int>(model_.frames_.size()) - 1;
  model_.surfaces_.push_back(std::move(s));
  return *this;
}

ModelBuilder& ModelBuilder::addVisual(Geometry g) {
  auto lf = model_.findFrame(g.link);
  if (!lf)
    throw ModelError(fmt::format("model '{}': visual on unknown link '{}'", model_.name_, g.link));
  g.frame = *lf;
  model_.visuals_.push_back(std::move(g));
  return *this;
}

ModelBuilder& ModelBuilder::addCollision(Geometry g) {
  auto lf = model_.findFrame(g.link);
  if (!lf)
    throw ModelError(
        fmt::format("model '{}': collision on unknown link '{}'", model_.name_, g.link));
  g.frame = *lf;
  model_.collisions_.push_back(std::move(g));
  return *this;
}

ModelBuilder& ModelBuilder::addPosture(const std::string& name, std::map<std::string, double> j) {
  model_.postures_[name] = std::move(j);
  return *this;
}

ModelBuilder& ModelBuilder::setGravity(const Eigen::Vector3d& gravity) {
  model_.gravity_ = gravity;
  return *this;
}

ModelBuilder& ModelBuilder::setSourceFile(std::string file) {
  model_.sourceFile_ = std::move(file);
  return *this;
}

ModelBuilder& ModelBuilder::addWarning(std::string warning) {
  model_.loadWarnings_.push_back(std::move(warning));
  return *this;
}

Model ModelBuilder::build() {
  if (!hasRoot_) throw ModelError(fmt::format("model '{}': no root link", model_.name_));
  model_.finalize();
  for (const auto& [body, joint] : limits_) {
    const Body& b = model_.body(body);
    if (joint.kind != JointKind::Continuous) {
      model_.lowerPosition_[b.idxQ] = joint.lower;
      model_.upperPosition_[b.idxQ] = joint.upper;
      // The neutral configuration must be a valid one: 0 when allowed, else the nearest limit.
      model_.neutral_[b.idxQ] = std::clamp(0.0, joint.lower, joint.upper);
    }
    model_.velocityLimit_[b.idxV] = joint.velocity;
    model_.effortLimit_[b.idxV] = joint.effort;
    model_.damping_[b.idxV] = joint.damping;
  }
  return model_.withPostures(model_.postures_);
}

}  // namespace mrqp
