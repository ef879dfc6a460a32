// com: the centre of mass of one entity, or the multi-entity CoM of several (robot + the
// box it carries, the paper's c_multi-robot), with horizontal and vertical weights and a
// reference that is a point or the centre of the current support polygon h(E1).

#include <fmt/format.h>

#include "mrqp/control/context.hpp"
#include "mrqp/control/support_polygon.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace mrqp {
namespace {

class ComTask final : public Task {
 public:
  ComTask(const ConfigNode& cfg, const ControlContext& ctx)
      : Task(configName(cfg, "com")), world_(*ctx.world) {
    configureTask(cfg, *this, 1000.0, 20.0);
    if (cfg.has("entities")) {
      for (const ConfigNode& n : cfg["entities"].elements()) {
        const std::string name = n.as<std::string>();
        auto id = world_.findEntity(name);
        if (!id) n.fail(fmt::format("unknown entity '{}'", name));
        if (!world_.entity(*id).model().hasFloatingBase())
          n.fail(fmt::format("entity '{}' has a fixed base: its CoM cannot be moved by a CoM task",
                             name));
        entities_.push_back(*id);
      }
      if (entities_.empty()) cfg["entities"].fail("expected at least one entity");
    } else {
      entities_.push_back(configEntity(cfg, world_));
    }
    support_ =
        cfg.has("support_entity") ? configEntity(cfg, world_, "support_entity") : entities_.front();
    const double h = cfg.getNonNegative("horizontal_weight", 1.0),
                 v = cfg.getNonNegative("vertical_weight", 1.0);
    dimWeights_ << h, h, v;
    const ConfigNode ref = cfg["reference"];
    if (!ref.isDefined() || (ref.isScalar() && ref.as<std::string>() == "current")) {
      mode_ = Mode::Current;
    } else if (ref.isScalar()) {
      const std::string s = ref.as<std::string>();
      if (s != "support_polygon")
        ref.fail(
            fmt::format("expected 'current', 'support_polygon' or a point [x, y, z], got '{}'", s));
      mode_ = Mode::SupportPolygon;
    } else {
      mode_ = Mode::Point;
      target_ = ref.as<Eigen::Vector3d>();
    }
    height_ = cfg.find<double>("height");
    error_.setZero(3);
    errorSpeed_.setZero(3);
    refVel_.setZero();
    refAcc_.setZero();
    points_.reserve(256);
    hull_.reserve(257);
  }

  std::string typeName() const override { return "com"; }

  void start() override {
    if (mode_ == Mode::Point) return;
    // Latch the current CoM (the world may not be updated yet: compute it from scratch).
    double m = 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int id : entities_) {
      Entity& e = world_.entity(id);
      m += e.mass();
      c += e.mass() * centerOfMassOf(e);
    }
    target_ = c / m;
    if (height_) target_.z() = *height_;
  }

  void layoutChanged(const VariableLayout& layout) override {
    rows_.reset(3);
    inQp_.clear();
    for (int id : entities_) {
      auto b = layout.accelerationBlock(id);
      if (!b)
        continue;  // single-robot mode: objects are left out of the CoM, as in the paper's baseline
      rows_.addBlock(layout, *b);
      inQp_.push_back(id);
    }
    if (inQp_.empty())
      throw Error(fmt::format("task '{}': none of its entities is in the QP", name()));
    rows_.dimensionWeights() = dimWeights_;
  }

  void update() override {
    Eigen::Vector3d c, v, bias;
    world_.combinedCom(inQp_, c, &v, &bias);
    double m = 0;
    for (int id : inQp_) m += world_.entity(id).mass();
    for (int i = 0; i < rows_.numBlocks(); ++i) {
      const Entity& e = world_.entity(inQp_[static_cast<std::size_t>(i)]);
      rows_.jacobian(i).noalias() = (e.mass() / m) * e.data().comJacobian();
    }
    rows_.bias() = bias;
    if (mode_ == Mode::SupportPolygon) {
      supportPolygon(world_, support_, points_, hull_);
      if (!hull_.empty()) target_.head<2>() = polygonCentroid(hull_);
    }
    error_ = c - target_;
    errorSpeed_ = v - refVel_;
    setDesiredFromErrors(refAcc_);
  }

  void setTarget(const Eigen::VectorXd& p, const Eigen::VectorXd& v,
                 const Eigen::VectorXd& a) override {
    if (p.size() != 3)
      throw Error(fmt::format("task '{}': a CoM target has 3 values, got {}", name(), p.size()));
    target_ = p;
    refVel_ = v.size() == 3 ? Eigen::Vector3d(v) : Eigen::Vector3d::Zero();
    refAcc_ = a.size() == 3 ? Eigen::Vector3d(a) : Eigen::Vector3d::Zero();
    if (mode_ == Mode::SupportPolygon || mode_ == Mode::Current) mode_ = Mode::Point;
  }

 private:
  enum class Mode { Current, Point, SupportPolygon };

  static Eigen::Vector3d centerOfMassOf(Entity& e) {
    return centerOfMass(e.model(), e.data(), e.q());
  }

  World& world_;
  std::vector<int> entities_, inQp_;
  int support_ = -1;
  Mode mode_ = Mode::Current;
  std::optional<double> height_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero(), refVel_, refAcc_, dimWeights_;
  std::vector<Eigen::Vector2d> points_, hull_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_com") {
  auto params = mrqp::commonTaskParams(1000.0, 20.0);
  params.push_back({"entity", "string", "", "entity whose CoM is driven (or use 'entities')"});
  params.push_back(
      {"entities", "list", "", "entities whose combined CoM is driven (robot + carried object)"});
  params.push_back({"support_entity", "string", "the first entity",
                    "entity whose support polygon is the reference"});
  params.push_back(
      {"reference", "string or vector", "current",
       "'current' (latched at start), 'support_polygon' (centre of h(E1)), or a point [x, y, z]"});
  params.push_back({"height", "number", "", "CoM height for 'current' and 'support_polygon' (m)"});
  params.push_back({"horizontal_weight", "number", "1", "weight of the x and y components"});
  params.push_back({"vertical_weight", "number", "1", "weight of the z component"});
  registrar.addTask({"com", "Centre of mass of one entity or of several (multi-robot CoM)", params},
                    [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                      return std::make_unique<mrqp::ComTask>(c, ctx);
                    });
}
