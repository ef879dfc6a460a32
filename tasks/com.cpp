// com: the centre of mass of one entity, or the multi-entity CoM of several (robot + the
// box it carries, the paper's c_multi-robot), with horizontal and vertical weights and a
// reference that is a point or the centre of the current support polygon h(E1). The typed
// handle is mrqp/tasks/com_task.hpp.

#include <fmt/format.h>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/control/support_polygon.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/tasks/com_task.hpp"

namespace mrqp {
namespace {

class ComTaskImpl final : public ComTask {
 public:
  ComTaskImpl(const ComTaskConfig& cfg, const ControlContext& ctx)
      : ComTask(cfg.name, cfg.weight), world_(*ctx.world) {
    setStiffness(cfg.stiffness);
    for (const std::string& name : cfg.entities) {
      const int id = world_.entityId(name);
      if (!world_.entity(id).model().hasFloatingBase())
        throw Error(
            fmt::format("task '{}': entity '{}' has a fixed base: its CoM cannot be moved "
                        "by a CoM task",
                        cfg.name, name));
      entities_.push_back(id);
    }
    if (entities_.empty())
      throw Error(fmt::format("task '{}': expected at least one entity", cfg.name));
    support_ = cfg.supportEntity.empty() ? entities_.front() : world_.entityId(cfg.supportEntity);
    dimWeights_ << cfg.horizontalWeight, cfg.horizontalWeight, cfg.verticalWeight;
    mode_ = cfg.reference;
    target_ = cfg.point;
    height_ = cfg.height;
    error_.setZero(3);
    errorSpeed_.setZero(3);
    refVel_.setZero();
    refAcc_.setZero();
    points_.reserve(256);
    hull_.reserve(257);
  }

  std::string typeName() const override { return kType; }

  void start() override {
    if (mode_ == Mode::Point) return;
    // Latch the current CoM (the world may not be updated yet: compute it from scratch).
    double m = 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int id : entities_) {
      Entity& e = world_.entity(id);
      m += e.mass();
      c += e.mass() * centerOfMass(e.model(), e.data(), e.q());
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

  void setReference(const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                    const Eigen::Vector3d& a) override {
    target_ = p;
    refVel_ = v;
    refAcc_ = a;
    mode_ = Mode::Point;
  }

  void setTarget(const Eigen::VectorXd& p, const Eigen::VectorXd& v,
                 const Eigen::VectorXd& a) override {
    if (p.size() != 3)
      throw Error(fmt::format("task '{}': a CoM target has 3 values, got {}", name(), p.size()));
    setReference(p, v.size() == 3 ? Eigen::Vector3d(v) : Eigen::Vector3d::Zero(),
                 a.size() == 3 ? Eigen::Vector3d(a) : Eigen::Vector3d::Zero());
  }

 private:
  using Mode = ComTaskConfig::Reference;

  World& world_;
  std::vector<int> entities_, inQp_;
  int support_ = -1;
  Mode mode_ = Mode::Current;
  std::optional<double> height_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero(), refVel_, refAcc_, dimWeights_;
  std::vector<Eigen::Vector2d> points_, hull_;
};

// `reference`: 'current', 'support_polygon' or a point [x, y, z].
void readReference(const ConfigNode& ref, ComTaskConfig& c) {
  if (ref.isScalar()) {
    const std::string s = ref.as<std::string>();
    if (s != "current" && s != "support_polygon")
      ref.fail(
          fmt::format("expected 'current', 'support_polygon' or a point [x, y, z], got '{}'", s));
    c.reference = s == "current" ? ComTaskConfig::Reference::Current
                                 : ComTaskConfig::Reference::SupportPolygon;
    return;
  }
  c.reference = ComTaskConfig::Reference::Point;
  c.point = ref.as<Eigen::Vector3d>();
}

// `entity`: one entity, the same as `entities: [it]`.
SchemaField entityField() {
  SchemaField f = anyField(
      "entity", {.doc = "entity whose CoM is driven (or use `entities`)", .format = "entity"});
  f.kind = ValueKind::String;
  return f;
}

const Binding<ComTaskConfig>& binding() {
  using C = ComTaskConfig;
  static const Binding<C> b = [] {
    Binding<C> s("com", "Centre of mass of one entity or of several (multi-robot CoM)");
    taskFields(s)
        .custom(entityField(),
                [](const ConfigNode& n, C& c) { c.entities = {n.as<std::string>()}; })
        .field("entities", &C::entities,
               {.doc = "entities whose combined CoM is driven (robot + carried object)",
                .format = "entity"})
        .field("support_entity", &C::supportEntity,
               {.doc = "entity whose support polygon is the reference",
                .format = "entity",
                .defaultText = "the first entity"})
        .custom(anyField("reference",
                         {.doc = "`current` (latched at start), `support_polygon` (centre of "
                                 "h(E1)), or a point [x, y, z]",
                          .unit = "m",
                          .defaultText = "`current`"}),
                readReference)
        .field("height", &C::height,
               {.doc = "CoM height for `current` and `support_polygon`", .unit = "m"})
        .field("horizontal_weight", &C::horizontalWeight,
               {.doc = "weight of the x and y components", .min = 0.0})
        .field("vertical_weight", &C::verticalWeight,
               {.doc = "weight of the z component", .min = 0.0});
    return s;
  }();
  return b;
}

// The YAML's entity names, checked where they are written.
void checkEntities(const ConfigNode& cfg, const World& world) {
  if (!cfg.has("entities")) {
    configEntity(cfg, world);
  } else {
    for (const ConfigNode& n : cfg["entities"].elements()) {
      const std::string name = n.as<std::string>();
      auto id = world.findEntity(name);
      if (!id) n.fail(fmt::format("unknown entity '{}'", name));
      if (!world.entity(*id).model().hasFloatingBase())
        n.fail(fmt::format("entity '{}' has a fixed base: its CoM cannot be moved by a CoM task",
                           name));
    }
    if (cfg["entities"].size() == 0) cfg["entities"].fail("expected at least one entity");
  }
  if (cfg.has("support_entity")) configEntity(cfg, world, "support_entity");
}

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("task_com") {
  registrar.addTask({"com", "Centre of mass of one entity or of several (multi-robot CoM)",
                     mrqp::binding().schema()},
                    [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                      mrqp::checkEntities(c, *ctx.world);
                      return std::make_unique<mrqp::ComTaskImpl>(mrqp::binding().load(c), ctx);
                    });
  mrqp::registerTypedTask<mrqp::ComTask>(
      registrar, [](const mrqp::ComTaskConfig& c, const mrqp::ControlContext& ctx) {
        return std::make_unique<mrqp::ComTaskImpl>(c, ctx);
      });
}
