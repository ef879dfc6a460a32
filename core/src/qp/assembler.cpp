#include "mrqp/qp/assembler.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mrqp/error.hpp"

namespace mrqp {

std::string QpDescription::describe(const QpRowRef& row) const {
  const auto i = static_cast<std::size_t>(row.index);
  switch (row.kind) {
    case QpRowRef::Kind::Equality:
      return i < equalities.size() ? equalities[i] : fmt::format("equality row {}", row.index);
    case QpRowRef::Kind::Inequality:
      return fmt::format(
          "{} {}",
          i < inequalities.size() ? inequalities[i] : fmt::format("inequality row {}", row.index),
          row.upper ? "upper" : "lower");
    case QpRowRef::Kind::Bound: {
      const auto& owners = row.upper ? upperBounds : lowerBounds;
      const std::string var = i < variables.size() ? variables[i] : fmt::format("x[{}]", row.index);
      const std::string who = i < owners.size() && !owners[i].empty() ? owners[i] : "bound";
      return fmt::format("{} on {} {}", who, var, row.upper ? "upper" : "lower");
    }
  }
  return "?";
}

void QpAssembler::setRegularization(double accelerations, double forces) {
  regAcc_ = accelerations;
  regForce_ = forces;
}

void QpAssembler::layoutChanged(const VariableLayout& layout, const std::vector<const Task*>& tasks,
                                const std::vector<const Constraint*>& constraints) {
  layout_ = &layout;
  const int n = layout.size();
  int me = 0, mi = 0;
  for (const Constraint* c : constraints)
    for (const ConstraintRows& s : c->rowSets()) {
      if (s.type() == ConstraintRows::Type::Equality)
        me += s.numRows();
      else if (s.type() == ConstraintRows::Type::Inequality)
        mi += s.numRows();
      else if (s.numRows() != layout.block(s.boundsBlock()).size)
        throw Error(fmt::format(
            "constraint '{}': bounds rows ({}) differ from the size of block '{}' ({})", c->name(),
            s.numRows(), layout.block(s.boundsBlock()).name, layout.block(s.boundsBlock()).size));
    }
  qp_.resize(n, me, mi);
  description_ = QpDescription();
  description_.variables.reserve(static_cast<std::size_t>(n));
  for (int col = 0; col < n; ++col) description_.variables.push_back(layout.columnName(col));
  description_.lowerBounds.assign(static_cast<std::size_t>(n), "");
  description_.upperBounds.assign(static_cast<std::size_t>(n), "");
  for (const Constraint* c : constraints)
    for (const ConstraintRows& s : c->rowSets()) {
      if (s.type() == ConstraintRows::Type::Equality)
        for (const auto& r : s.rowNames())
          description_.equalities.push_back(r.empty() ? c->name() : r);
      else if (s.type() == ConstraintRows::Type::Inequality)
        for (const auto& r : s.rowNames())
          description_.inequalities.push_back(r.empty() ? c->name() : r);
      else {
        const VariableBlock& b = layout.block(s.boundsBlock());
        for (int k = 0; k < b.size; ++k) {
          auto add = [&](std::string& who) { who += (who.empty() ? "" : " & ") + c->name(); };
          add(description_.lowerBounds[static_cast<std::size_t>(b.offset + k)]);
          add(description_.upperBounds[static_cast<std::size_t>(b.offset + k)]);
        }
      }
    }
  weightedJ_.clear();
  weightedResidual_.clear();
  for (const Task* t : tasks) {
    int cols = 0;
    for (int i = 0; i < t->rows().numBlocks(); ++i)
      cols = std::max(cols, layout.block(t->rows().layoutBlock(i)).size);
    weightedJ_.emplace_back(Eigen::MatrixXd::Zero(t->rows().dimension(), cols));
    weightedResidual_.emplace_back(Eigen::VectorXd::Zero(t->rows().dimension()));
  }
}

void QpAssembler::assemble(const std::vector<const Task*>& tasks,
                           const std::vector<const Constraint*>& constraints) {
  const VariableLayout& layout = *layout_;
  qp_.H.setZero();
  qp_.g.setZero();
  for (const VariableBlock& b : layout.blocks())
    qp_.H.diagonal()
        .segment(b.offset, b.size)
        .setConstant(b.kind == VariableBlock::Kind::Acceleration ? regAcc_ : regForce_);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const TaskRows& rows = tasks[t]->rows();
    const double w = tasks[t]->weight();
    if (w == 0.0 || rows.dimension() == 0) continue;
    Eigen::VectorXd& wr = weightedResidual_[t];
    wr = rows.bias() - rows.desired();
    wr.array() *= w * rows.dimensionWeights().array();
    if (rows.isSelection()) {
      const int off = layout.block(rows.selectionBlock()).offset;
      for (int k = 0; k < rows.dimension(); ++k) {
        const int col = off + rows.selection()[static_cast<std::size_t>(k)];
        qp_.H(col, col) += w * rows.dimensionWeights()[k];
        qp_.g[col] += wr[k];
      }
      continue;
    }
    Eigen::MatrixXd& wj = weightedJ_[t];
    for (int i = 0; i < rows.numBlocks(); ++i) {
      const VariableBlock& bi = layout.block(rows.layoutBlock(i));
      const Eigen::MatrixXd& Ji = rows.jacobian(i);
      auto WJi = wj.leftCols(bi.size);
      WJi.noalias() = (w * rows.dimensionWeights()).asDiagonal() * Ji;
      qp_.g.segment(bi.offset, bi.size).noalias() += Ji.transpose() * wr;
      for (int j = 0; j < rows.numBlocks(); ++j) {
        const VariableBlock& bj = layout.block(rows.layoutBlock(j));
        // Only the lower triangle: the upper one is mirrored once at the end.
        if (bj.offset > bi.offset) continue;
        qp_.H.block(bi.offset, bj.offset, bi.size, bj.size).noalias() +=
            WJi.transpose() * rows.jacobian(j);
      }
    }
  }
  // Blocks were added lower-triangle-wise (diagonal blocks in full): mirror the strict lower.
  qp_.H.triangularView<Eigen::StrictlyUpper>() = qp_.H.transpose();

  qp_.xl.setConstant(-kInf);
  qp_.xu.setConstant(kInf);
  Eigen::Index eqRow = 0, inRow = 0;
  for (const Constraint* c : constraints)
    for (const ConstraintRows& s : c->rowSets()) {
      const Eigen::Index m = s.numRows();
      switch (s.type()) {
        case ConstraintRows::Type::Equality:
          for (int i = 0; i < s.numBlocks(); ++i) {
            const VariableBlock& b = layout.block(s.layoutBlock(i));
            qp_.A.block(eqRow, b.offset, m, b.size) = s.coefficients(i);
          }
          qp_.b.segment(eqRow, m) = s.lower();
          eqRow += m;
          break;
        case ConstraintRows::Type::Inequality:
          for (int i = 0; i < s.numBlocks(); ++i) {
            const VariableBlock& b = layout.block(s.layoutBlock(i));
            qp_.C.block(inRow, b.offset, m, b.size) = s.coefficients(i);
          }
          qp_.l.segment(inRow, m) = s.lower();
          qp_.u.segment(inRow, m) = s.upper();
          inRow += m;
          break;
        case ConstraintRows::Type::Bounds: {
          const VariableBlock& b = layout.block(s.boundsBlock());
          qp_.xl.segment(b.offset, b.size) = qp_.xl.segment(b.offset, b.size).cwiseMax(s.lower());
          qp_.xu.segment(b.offset, b.size) = qp_.xu.segment(b.offset, b.size).cwiseMin(s.upper());
          break;
        }
      }
    }
}

double QpAssembler::taskCost(const Task& task, const VariableLayout& layout,
                             const Eigen::VectorXd& x) {
  const TaskRows& rows = task.rows();
  Eigen::VectorXd r = rows.bias() - rows.desired();
  if (rows.isSelection()) {
    const int off = layout.block(rows.selectionBlock()).offset;
    for (int k = 0; k < rows.dimension(); ++k)
      r[k] += x[off + rows.selection()[static_cast<std::size_t>(k)]];
  } else {
    for (int i = 0; i < rows.numBlocks(); ++i) {
      const VariableBlock& b = layout.block(rows.layoutBlock(i));
      r += rows.jacobian(i) * x.segment(b.offset, b.size);
    }
  }
  return 0.5 * task.weight() * (r.array().square() * rows.dimensionWeights().array()).sum();
}

}  // namespace mrqp
