#pragma once
/// @file
/// Assembly of tasks and constraints into one QpProblem, in two phases.

#include <string>
#include <vector>

#include "mrqp/qp/constraint.hpp"
#include "mrqp/qp/qp_problem.hpp"
#include "mrqp/qp/task.hpp"
#include "mrqp/qp/variable_layout.hpp"

namespace mrqp {

/// Names of the variables and rows of an assembled QP.
struct QpDescription {
  std::vector<std::string> variables;     ///< n
  std::vector<std::string> equalities;    ///< rows of A
  std::vector<std::string> inequalities;  ///< rows of C
  /// For each variable, who set its lower and upper bound ("" when unbounded).
  std::vector<std::string> lowerBounds, upperBounds;
  /// Description of one row of a QpSolution conflict.
  std::string describe(const QpRowRef& row) const;
};

/// Builds `min ½ xᵀHx + gᵀx s.t. Ax = b, l ≤ Cx ≤ u, xl ≤ x ≤ xu` from tasks and constraints.
///
/// layoutChanged() sizes the problem and records where every constraint row goes (it may
/// allocate); assemble() then only writes numbers (it must not allocate). H gets a small
/// diagonal regularization so that it is positive definite even where no task acts.
class QpAssembler {
 public:
  /// Regularization added to H's diagonal: `accelerations` on acceleration columns,
  /// `forces` on contact-force columns.
  void setRegularization(double accelerations, double forces);

  /// Phase 1: sizes everything for `layout`, with tasks and constraints already told of it.
  void layoutChanged(const VariableLayout& layout, const std::vector<const Task*>& tasks,
                     const std::vector<const Constraint*>& constraints);
  /// Phase 2: fills the QP from the tasks' and constraints' current rows.
  void assemble(const std::vector<const Task*>& tasks,
                const std::vector<const Constraint*>& constraints);

  const QpProblem& problem() const { return qp_; }
  const QpDescription& description() const { return description_; }

  /// The cost of one task at x: ½ w rᵀ W r (for reports).
  static double taskCost(const Task& task, const VariableLayout& layout, const Eigen::VectorXd& x);

 private:
  const VariableLayout* layout_ = nullptr;
  QpProblem qp_;
  QpDescription description_;
  double regAcc_ = 1e-7, regForce_ = 1e-7;
  std::vector<Eigen::MatrixXd> weightedJ_;  // per task: W J of its first... all blocks stacked
  std::vector<Eigen::VectorXd> weightedResidual_;
};

}  // namespace mrqp
