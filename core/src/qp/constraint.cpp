#include "mrqp/qp/constraint.hpp"

#include <cassert>

#include "mrqp/qp/qp_problem.hpp"

namespace mrqp {

void ConstraintRows::reset(Type type, int rows, int boundsBlock) {
  type_ = type;
  boundsBlock_ = boundsBlock;
  blocks_.clear();
  lower_.setConstant(rows, -kInf);
  upper_.setConstant(rows, kInf);
  if (type == Type::Equality) lower_.setZero();
  names_.assign(static_cast<std::size_t>(rows), "");
}

int ConstraintRows::addBlock(const VariableLayout& layout, int layoutBlock) {
  assert(type_ != Type::Bounds);
  blocks_.push_back(
      {layoutBlock, Eigen::MatrixXd::Zero(numRows(), layout.block(layoutBlock).size)});
  return static_cast<int>(blocks_.size()) - 1;
}

Constraint::Constraint(std::string name) : name_(std::move(name)) {}
Constraint::~Constraint() = default;

}  // namespace mrqp
