#include "mrqp/qp/task.hpp"

#include <fmt/format.h>

#include <cassert>

#include "mrqp/error.hpp"

namespace mrqp {

void TaskRows::reset(int dimension) {
  blocks_.clear();
  selection_.clear();
  selectionBlock_ = -1;
  bias_.setZero(dimension);
  desired_.setZero(dimension);
  dimWeights_.setOnes(dimension);
}

int TaskRows::addBlock(const VariableLayout& layout, int layoutBlock) {
  assert(selection_.empty());
  blocks_.push_back(
      {layoutBlock, Eigen::MatrixXd::Zero(dimension(), layout.block(layoutBlock).size)});
  return static_cast<int>(blocks_.size()) - 1;
}

void TaskRows::setSelection(const VariableLayout& layout, int layoutBlock,
                            std::vector<int> columns) {
  assert(blocks_.empty() && static_cast<int>(columns.size()) == dimension());
  (void)layout;
  selectionBlock_ = layoutBlock;
  selection_ = std::move(columns);
}

Task::Task(std::string name, double weight) : name_(std::move(name)), weight_(weight) {}
Task::~Task() = default;

void Task::setTarget(const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&) {
  throw Error(fmt::format("task '{}' ({}) has no vector target", name_, typeName()));
}

void Task::setTargetPose(const SE3&, const Vector6d&, const Vector6d&) {
  throw Error(fmt::format("task '{}' ({}) has no pose target", name_, typeName()));
}

}  // namespace mrqp
