#include "mrqp/control/equation_of_motion_rows.hpp"

#include <utility>

namespace mrqp {

EquationOfMotionRows::EquationOfMotionRows(const World& world, const VariableLayout& layout,
                                           int entity, std::vector<int> dofs,
                                           ConstraintRows::Type type, ConstraintRows& set)
    : entity_(entity), dofs_(std::move(dofs)) {
  set.reset(type, static_cast<int>(dofs_.size()));
  set.addBlock(layout, layout.accelerationBlock(entity).value());
  for (const VariableBlock& f : layout.blocks()) {
    if (f.kind != VariableBlock::Kind::ContactForce) continue;
    const Contact& c = world.contact(f.owner);
    if (c.entityA != entity && c.entityB != entity) continue;
    set.addBlock(layout, layout.forceBlock(f.owner).value());
    contacts_.push_back({f.owner, c.entityA == entity});
  }
}

std::vector<int> EquationOfMotionRows::entitiesOf(const VariableLayout& layout) {
  std::vector<int> entities;
  for (const VariableBlock& b : layout.blocks())
    if (b.kind == VariableBlock::Kind::Acceleration) entities.push_back(b.owner);
  return entities;
}

void EquationOfMotionRows::fillCoefficients(const World& world, ConstraintRows& set) const {
  const Eigen::MatrixXd& M = world.entity(entity_).data().massMatrix();
  Eigen::MatrixXd& C = set.coefficients(0);
  for (std::size_t r = 0; r < dofs_.size(); ++r)
    C.row(static_cast<Eigen::Index>(r)) = M.row(dofs_[r]);
  for (std::size_t i = 0; i < contacts_.size(); ++i) {
    const ContactKinematics& k = world.contactKinematics(contacts_[i].contact);
    const Eigen::MatrixXd& JtG = contacts_[i].isA ? k.JAtG : k.JBtG;
    // A receives +Gλ, B the opposite (Newton's third law): moved to the left-hand side.
    const double sign = contacts_[i].isA ? -1.0 : 1.0;
    Eigen::MatrixXd& Cf = set.coefficients(static_cast<int>(i) + 1);
    for (std::size_t r = 0; r < dofs_.size(); ++r)
      Cf.row(static_cast<Eigen::Index>(r)) = sign * JtG.row(dofs_[r]);
  }
}

}  // namespace mrqp
