#include "mrqp/control/entity.hpp"

#include <fmt/format.h>

#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"

namespace mrqp {

const char* toString(EntityKind kind) {
  switch (kind) {
    case EntityKind::Robot:
      return "robot";
    case EntityKind::Object:
      return "object";
    case EntityKind::Articulated:
      return "articulated";
    case EntityKind::Environment:
      return "environment";
  }
  return "?";
}

Entity::Entity(std::string name, std::shared_ptr<const Model> model, EntityKind kind)
    : name_(std::move(name)), model_(std::move(model)), kind_(kind), data_(*model_) {
  q_ = model_->neutralConfiguration();
  v_.setZero(model_->nv());
  qdd_.setZero(model_->nv());
  tau_.setZero(model_->nv());
  step_.setZero(model_->nv());
  actuatedMask_.assign(static_cast<std::size_t>(model_->nv()), false);
  if (kind_ == EntityKind::Environment && model_->nv() != 0)
    throw Error(
        fmt::format("entity '{}': an environment entity must have no degrees of freedom "
                    "(model '{}' has {})",
                    name_, model_->name(), model_->nv()));
  if (kind_ == EntityKind::Robot)
    for (int k = model_->firstActuatedDof(); k < model_->nv(); ++k) {
      actuated_.push_back(k);
      actuatedMask_[static_cast<std::size_t>(k)] = true;
    }
}

void Entity::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  if (q.size() != nq() || v.size() != nv())
    throw Error(fmt::format("entity '{}': state sizes ({}, {}) differ from nq = {}, nv = {}", name_,
                            q.size(), v.size(), nq(), nv()));
  if (!q.allFinite() || !v.allFinite())
    throw Error(fmt::format("entity '{}': state has NaN or infinite values", name_));
  q_ = q;
  v_ = v;
}

void Entity::integrateAccelerations(double dt) {
  v_ += dt * qdd_;
  step_ = dt * v_;
  integrate(*model_, q_, step_, q_);
}

void Entity::setSprings(std::vector<JointSpring> springs) {
  for (const JointSpring& s : springs)
    if (s.dof < 0 || s.dof >= nv())
      throw Error(
          fmt::format("entity '{}': spring on velocity index {} out of range", name_, s.dof));
  springs_ = std::move(springs);
}

void Entity::passiveTorques(Eigen::VectorXd& tau) const {
  tau.setZero(nv());
  for (int k = model_->firstActuatedDof(); k < nv(); ++k)
    if (!actuatedMask_[static_cast<std::size_t>(k)]) tau[k] -= model_->damping()[k] * v_[k];
  for (const JointSpring& s : springs_) {
    const int iq = model_->body(model_->dofBody(s.dof)).idxQ;
    tau[s.dof] += -s.stiffness * (q_[iq] - s.rest) - s.damping * v_[s.dof];
  }
}

void Entity::setModel(std::shared_ptr<const Model> model) {
  const auto sameBodies = [&] {
    if (!model || model->numBodies() != model_->numBodies()) return false;
    for (int b = 0; b < model->numBodies(); ++b)
      if (model->body(b).jointType != model_->body(b).jointType ||
          model->body(b).parent != model_->body(b).parent)
        return false;
    return true;
  };
  if (!sameBodies() || model->nq() != model_->nq() || model->nv() != model_->nv())
    throw Error(fmt::format("entity '{}': a replacement model must have the structure of '{}'",
                            name_, model_->name()));
  model_ = std::move(model);
}

}  // namespace mrqp
