#pragma once
/// @file
/// The multi-robot QP controller: one QP per tick over every entity in the world and the
/// forces of every contact, assembled from task and constraint plugins.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "mrqp/control/world.hpp"
#include "mrqp/qp/assembler.hpp"
#include "mrqp/qp/constraint.hpp"
#include "mrqp/qp/qp_solver.hpp"
#include "mrqp/qp/task.hpp"

namespace mrqp {

/// The paper's two formulations: the objects' dynamics in the QP, or left out.
enum class ControllerMode { MultiRobot, SingleRobot };

/// Where the objects' state comes from at the start of each tick: the QP's own integration
/// of its plan (open loop), or the sensed world (the closed loop; the run loop reads it).
enum class ObjectState { Planned, Sensed };

/// Controller settings (YAML `controller:`).
struct ControllerOptions {
  double dt = 0.005;  ///< Control period (s).
  ControllerMode mode = ControllerMode::MultiRobot;
  ObjectState objectState = ObjectState::Planned;
  double accelerationRegularization = 1e-7;
  double forceRegularization = 1e-6;
};

/// What one tick did.
struct TickReport {
  QpStatus status = QpStatus::InvalidInput;
  int iterations = 0;
  double dynamicsSeconds = 0, assemblySeconds = 0, solveSeconds = 0;
  bool layoutRebuilt = false;
  std::string failure;  ///< When not optimal: what failed, with the offending rows by name.
};

/// The multi-robot QP. Owns its tasks, constraints and solver; works on a World it does not
/// own. Between topology changes (contacts made or broken) a tick allocates nothing.
class MultiRobotQp {
 public:
  MultiRobotQp(World& world, std::unique_ptr<QpSolver> solver, ControllerOptions options = {});
  ~MultiRobotQp();

  World& world() { return world_; }
  const World& world() const { return world_; }
  const ControllerOptions& options() const { return options_; }
  /// Switches between multi-robot and single-robot formulations (objects in or out).
  void setMode(ControllerMode mode);

  /// Adds a task (its start() is called); throws Error when the name is taken.
  Task& addTask(std::unique_ptr<Task> task);
  /// Removes a task by name (teardown() is called); false when absent.
  bool removeTask(std::string_view name);
  /// Removes `task` (teardown() is called); false when it is not in this controller.
  bool removeTask(const Task& task);
  Task* findTask(std::string_view name);
  Constraint& addConstraint(std::unique_ptr<Constraint> constraint);
  bool removeConstraint(std::string_view name);
  Constraint* findConstraint(std::string_view name);
  const std::vector<std::unique_ptr<Task>>& tasks() const { return tasks_; }
  const std::vector<std::unique_ptr<Constraint>>& constraints() const { return constraints_; }
  QpSolver& solver() { return *solver_; }

  /// One tick at the current world state: dynamics, layout (only after a topology change),
  /// task and constraint updates, assembly, solve, and results written to the entities
  /// (qdd, tau) and to contactWrench(). On failure the entities get qdd = 0 and the report
  /// says which rows failed; nothing is left half-written.
  const TickReport& tick();
  const TickReport& lastReport() const { return report_; }

  /// Advances every entity in the QP by dt with the last accelerations (semi-implicit
  /// Euler: v += qdd dt, q ⊕= v dt). For runs without a simulator.
  void integrate(double dt);

  /// Wrench on A of contact `i` (world axes, about the origin of A's surface frame) and
  /// the forces at each contact point (3 × points), from the last solution.
  const Vector6d& contactWrench(int contact) const {
    return wrenches_[static_cast<std::size_t>(contact)];
  }
  const Matrix3Xd& contactPointForces(int contact) const {
    return pointForces_[static_cast<std::size_t>(contact)];
  }

  const VariableLayout& layout() const { return layout_; }
  const QpAssembler& assembler() const { return assembler_; }
  const QpSolution& solution() const { return solution_; }

 private:
  void rebuildLayout();
  void scatter();
  // The failed solve's conflicting rows for a message, grouped by family.
  std::string summarizeConflict() const;

  World& world_;
  std::unique_ptr<QpSolver> solver_;
  ControllerOptions options_;
  std::vector<std::unique_ptr<Task>> tasks_;
  std::vector<std::unique_ptr<Constraint>> constraints_;
  std::vector<const Task*> taskView_;
  std::vector<const Constraint*> constraintView_;
  VariableLayout layout_;
  QpAssembler assembler_;
  QpSolution solution_;
  TickReport report_;
  unsigned long builtVersion_ = ~0ul;
  bool listsChanged_ = true;
  std::vector<Vector6d> wrenches_;
  std::vector<Matrix3Xd> pointForces_;
  Eigen::VectorXd scratchTau_, scratchQ_;
};

}  // namespace mrqp
