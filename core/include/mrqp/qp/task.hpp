#pragma once
/// @file
/// The Task interface: an objective in task space, mapped to QP columns by the assembler.

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "mrqp/model/spatial.hpp"
#include "mrqp/qp/variable_layout.hpp"

namespace mrqp {

/// The rows of a task: the residual `r = Σ_b J_b x_b + bias − desired`, weighted by
/// `weight · dimensionWeights`, enters the cost as ½ rᵀ W r. Blocks are set up when the
/// layout changes (allocation allowed) and refilled every tick (no allocation).
class TaskRows {
 public:
  /// Starts a new layout with `dimension` rows and no blocks.
  void reset(int dimension);
  /// Adds a dense Jacobian block over layout block `layoutBlock` (its full width) and
  /// returns its slot.
  int addBlock(const VariableLayout& layout, int layoutBlock);
  /// Declares that the rows select columns of layout block `layoutBlock`: row k of the
  /// task is column `columns[k]` of the block (J = selection matrix, stored implicitly).
  void setSelection(const VariableLayout& layout, int layoutBlock, std::vector<int> columns);

  int dimension() const { return static_cast<int>(bias_.size()); }
  int numBlocks() const { return static_cast<int>(blocks_.size()); }
  bool isSelection() const { return !selection_.empty(); }
  /// Layout block and Jacobian of slot `i`.
  int layoutBlock(int i) const { return blocks_[static_cast<std::size_t>(i)].layoutBlock; }
  Eigen::MatrixXd& jacobian(int i) { return blocks_[static_cast<std::size_t>(i)].J; }
  const Eigen::MatrixXd& jacobian(int i) const { return blocks_[static_cast<std::size_t>(i)].J; }
  /// Selection form: the layout block and the selected columns.
  int selectionBlock() const { return selectionBlock_; }
  const std::vector<int>& selection() const { return selection_; }

  Eigen::VectorXd& bias() { return bias_; }
  const Eigen::VectorXd& bias() const { return bias_; }
  Eigen::VectorXd& desired() { return desired_; }
  const Eigen::VectorXd& desired() const { return desired_; }
  /// Per-dimension weights (ones after reset).
  Eigen::VectorXd& dimensionWeights() { return dimWeights_; }
  const Eigen::VectorXd& dimensionWeights() const { return dimWeights_; }

 private:
  struct Block {
    int layoutBlock;
    Eigen::MatrixXd J;
  };
  std::vector<Block> blocks_;
  std::vector<int> selection_;
  int selectionBlock_ = -1;
  Eigen::VectorXd bias_, desired_, dimWeights_;
};

/// A QP objective. Lifecycle (as in mc_rtc): configured by its factory from YAML, then
/// start() when it enters the controller, layoutChanged() whenever the variable layout is
/// rebuilt, update() every tick, teardown() when it leaves.
class Task {
 public:
  explicit Task(std::string name, double weight = 1.0);
  virtual ~Task();

  const std::string& name() const { return name_; }
  /// Registered type name ("posture", "com", ...).
  virtual std::string typeName() const = 0;
  double weight() const { return weight_; }
  void setWeight(double w) { weight_ = w; }
  /// Stiffness κ of eq. (7): desired = ref_acc − 2√κ (ġ − ġ_ref) − κ (g − g_ref).
  double stiffness() const { return stiffness_; }
  void setStiffness(double kappa) { stiffness_ = kappa; }

  /// Called once when the task enters a controller (e.g. to latch the current pose).
  virtual void start() {}
  /// Sizes the rows for a new layout. May allocate. Throws Error when the task cannot exist
  /// in this layout (e.g. its entity has no variables).
  virtual void layoutChanged(const VariableLayout& layout) = 0;
  /// Refills the rows from the current world state. Must not allocate.
  virtual void update() = 0;
  /// Called when the task leaves the controller.
  virtual void teardown() {}

  /// Sets a vector target g_ref with its rate and acceleration (CoM: 3 values; posture: one
  /// per joint). Throws Error for tasks without a vector target.
  virtual void setTarget(const Eigen::VectorXd& position, const Eigen::VectorXd& velocity,
                         const Eigen::VectorXd& acceleration);
  /// Sets a pose target with its twist and acceleration (world axes). Throws Error for
  /// tasks without a pose target.
  virtual void setTargetPose(const SE3& pose, const Vector6d& velocity,
                             const Vector6d& acceleration);

  const TaskRows& rows() const { return rows_; }
  /// Task-space error g − g_ref and its rate ġ − ġ_ref after the last update.
  const Eigen::VectorXd& error() const { return error_; }
  const Eigen::VectorXd& errorSpeed() const { return errorSpeed_; }

 protected:
  /// Writes eq. (7) into rows_.desired() from error_, errorSpeed_ and a reference acceleration.
  template <class Derived>
  void setDesiredFromErrors(const Eigen::MatrixBase<Derived>& refAcceleration);

  TaskRows rows_;
  Eigen::VectorXd error_, errorSpeed_;

 private:
  std::string name_;
  double weight_;
  double stiffness_ = 0;
};

template <class Derived>
void Task::setDesiredFromErrors(const Eigen::MatrixBase<Derived>& refAcceleration) {
  const double kp = stiffness_, kd = 2.0 * std::sqrt(stiffness_);
  rows_.desired().noalias() = refAcceleration - kd * errorSpeed_ - kp * error_;
}

}  // namespace mrqp
