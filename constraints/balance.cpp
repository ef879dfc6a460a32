// balance: the capture point of the robot's CoM (or the multi-entity CoM of the robot and
// what it carries), predicted `horizon` ahead, stays `margin` inside the support polygon of
// the robot's environment contacts: one inequality per polygon edge on the CoM acceleration.
// Tracking a demonstration then yields where following it would topple the robot (a human
// bending further over its feet than the robot's mass distribution allows), instead of the
// CoM task's weight against the tracking tasks deciding it.
//
// With xi = c + c'/w (w = sqrt(g / h), h the CoM height above the supports) and an edge's
// outward normal n and offset d: n . (xi + xi' T) <= d - margin, xi' = c' + c''/w, c'' = J qdd
// + bias. A capture point already outside asks at most `max_acceleration` back, so that a push
// (or a support lost) makes the robot recover as fast as it can, not the QP infeasible.

#include <fmt/format.h>

#include <cmath>

#include "mrqp/config/schema.hpp"
#include "mrqp/control/context.hpp"
#include "mrqp/control/support_polygon.hpp"
#include "mrqp/error.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "mrqp/qp/constraint.hpp"

namespace mrqp {
namespace {

struct BalanceConfig {
  std::string name = "balance";
  std::vector<std::string> entities{"robot"};
  std::string supportEntity;  // the first entity when empty
  double margin = 0.02, horizon = 0.1, maxAcceleration = 3.0;
};

const Binding<BalanceConfig>& binding() {
  using C = BalanceConfig;
  static const Binding<C> b = std::move(
      Binding<C>("balance",
                 "Capture point of the (multi-entity) CoM kept inside the support polygon, one "
                 "row per edge")
          .field("name", &C::name, {.doc = "unique name in the controller"})
          .field("entities", &C::entities,
                 {.doc = "entities whose combined CoM is balanced (those in the QP)"})
          .field("support_entity", &C::supportEntity,
                 {.doc = "entity whose environment contacts make the support polygon",
                  .defaultText = "the first of entities"})
          .field("margin", &C::margin,
                 nonNegative("distance the capture point keeps inside every edge", "m"))
          .field("horizon", &C::horizon,
                 positive("how far ahead the capture point is predicted", "s"))
          .field("max_acceleration", &C::maxAcceleration,
                 positive("most CoM acceleration asked to bring a capture point back inside",
                          "m/s^2")));
  return b;
}

constexpr int kMaxEdges = 32;  // rows kept: the hull of a few feet and hands has fewer edges

class BalanceConstraint final : public Constraint {
 public:
  BalanceConstraint(const BalanceConfig& cfg, const ControlContext& ctx)
      : Constraint(cfg.name), world_(*ctx.world), cfg_(cfg) {
    for (const std::string& e : cfg.entities) entities_.push_back(world_.entityId(e));
    if (entities_.empty())
      throw Error(fmt::format("constraint '{}': expected at least one entity", cfg.name));
    support_ = cfg.supportEntity.empty() ? entities_.front() : world_.entityId(cfg.supportEntity);
    points_.reserve(256);
    hull_.reserve(257);
  }

  std::string typeName() const override { return "balance"; }

  void layoutChanged(const VariableLayout& layout) override {
    sets_.clear();
    inQp_.clear();
    ConstraintRows set;
    set.reset(ConstraintRows::Type::Inequality, kMaxEdges);
    for (int id : entities_)
      if (auto b = layout.accelerationBlock(id)) {
        set.addBlock(layout, *b);
        inQp_.push_back(id);
      }
    for (int k = 0; k < kMaxEdges; ++k)
      set.rowNames()[static_cast<std::size_t>(k)] = fmt::format("{}.edge{}", name(), k);
    if (!inQp_.empty()) sets_.push_back(std::move(set));
  }

  void update() override {
    if (sets_.empty()) return;
    ConstraintRows& set = sets_.front();
    for (int i = 0; i < set.numBlocks(); ++i) set.coefficients(i).setZero();
    set.lower().setConstant(-kInf);
    set.upper().setConstant(kInf);
    const double ground = supportPolygon(world_, support_, points_, hull_);
    if (hull_.size() < 3) return;  // no support, or a line of it: nothing to balance over
    Eigen::Vector3d c, v, bias;
    world_.combinedCom(inQp_, c, &v, &bias);
    const double g = std::abs(world_.entity(support_).model().gravity().z());
    const double h = c.z() - ground;
    const Eigen::Vector2d xi = capturePoint(c, v, h, g);
    const double w = std::sqrt(g / std::max(0.1, h));  // capturePoint's pendulum
    const double T = cfg_.horizon, gain = T / w;
    double mass = 0;
    for (int id : inQp_) mass += world_.entity(id).mass();
    const int edges = std::min<int>(kMaxEdges, static_cast<int>(hull_.size()));
    for (int k = 0; k < edges; ++k) {
      const Eigen::Vector2d& p0 = hull_[static_cast<std::size_t>(k)];
      const Eigen::Vector2d& p1 = hull_[static_cast<std::size_t>((k + 1) % hull_.size())];
      const Eigen::Vector2d e = p1 - p0;
      if (e.norm() < 1e-9) continue;
      const Eigen::Vector2d n = Eigen::Vector2d(e.y(), -e.x()).normalized();  // out of a CCW hull
      const double rhs =
          n.dot(p0) - cfg_.margin - n.dot(xi + v.head<2>() * T) - gain * n.dot(bias.head<2>());
      set.upper()[k] = std::max(rhs, -gain * cfg_.maxAcceleration);
      for (int i = 0; i < set.numBlocks(); ++i) {
        const Entity& ent = world_.entity(inQp_[static_cast<std::size_t>(i)]);
        const auto& J = ent.data().comJacobian();
        const double s = gain * ent.mass() / mass;
        // Row by row (n^T J for the horizontal rows): nothing allocated in the tick.
        set.coefficients(i).row(k).noalias() = (s * n.x()) * J.row(0) + (s * n.y()) * J.row(1);
      }
    }
  }

 private:
  const World& world_;
  BalanceConfig cfg_;
  std::vector<int> entities_, inQp_;
  int support_ = -1;
  std::vector<Eigen::Vector2d> points_, hull_;
};

}  // namespace
}  // namespace mrqp

MRQP_PLUGIN("constraint_balance") {
  registrar.addConstraint({"balance", mrqp::binding().schema()->doc(), mrqp::binding().schema()},
                          [](const mrqp::ConfigNode& c, const mrqp::ControlContext& ctx) {
                            return std::make_unique<mrqp::BalanceConstraint>(
                                mrqp::binding().load(c), ctx);
                          });
}
