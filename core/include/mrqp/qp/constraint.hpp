#pragma once
/// @file
/// The Constraint interface: rows over QP columns, every row named.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mrqp/qp/variable_layout.hpp"

namespace mrqp {

/// One set of constraint rows of one type:
/// - Equality: Σ_b C_b x_b = lower (upper is ignored);
/// - Inequality: lower ≤ Σ_b C_b x_b ≤ upper;
/// - Bounds: lower ≤ x_b ≤ upper on the variables of one layout block (rows = block size).
class ConstraintRows {
 public:
  enum class Type { Equality, Inequality, Bounds };

  /// Starts a layout with `rows` rows of `type`; for Bounds, `boundsBlock` is the layout
  /// block bounded (rows must equal its size).
  void reset(Type type, int rows, int boundsBlock = -1);
  /// Adds a dense coefficient block over layout block `layoutBlock`; returns its slot.
  int addBlock(const VariableLayout& layout, int layoutBlock);

  Type type() const { return type_; }
  int numRows() const { return static_cast<int>(lower_.size()); }
  int numBlocks() const { return static_cast<int>(blocks_.size()); }
  int layoutBlock(int i) const { return blocks_[static_cast<std::size_t>(i)].layoutBlock; }
  Eigen::MatrixXd& coefficients(int i) { return blocks_[static_cast<std::size_t>(i)].C; }
  const Eigen::MatrixXd& coefficients(int i) const {
    return blocks_[static_cast<std::size_t>(i)].C;
  }
  /// The block bounded by a Bounds set.
  int boundsBlock() const { return boundsBlock_; }
  Eigen::VectorXd& lower() { return lower_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  Eigen::VectorXd& upper() { return upper_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  /// One description per row, e.g. "torque_limits[robot/R_KNEE_P]".
  std::vector<std::string>& rowNames() { return names_; }
  const std::vector<std::string>& rowNames() const { return names_; }

 private:
  struct Block {
    int layoutBlock;
    Eigen::MatrixXd C;
  };
  Type type_ = Type::Equality;
  int boundsBlock_ = -1;
  std::vector<Block> blocks_;
  Eigen::VectorXd lower_, upper_;
  std::vector<std::string> names_;
};

/// A set of QP constraints, with the same lifecycle as Task.
class Constraint {
 public:
  explicit Constraint(std::string name);
  virtual ~Constraint();

  const std::string& name() const { return name_; }
  /// Registered type name ("dynamics", "contact", ...).
  virtual std::string typeName() const = 0;
  virtual void start() {}
  /// Sizes the row sets for a new layout (may allocate) and names every row.
  virtual void layoutChanged(const VariableLayout& layout) = 0;
  /// Refills coefficients and sides. Must not allocate.
  virtual void update() = 0;
  virtual void teardown() {}

  const std::vector<ConstraintRows>& rowSets() const { return sets_; }

 protected:
  std::vector<ConstraintRows> sets_;

 private:
  std::string name_;
};

}  // namespace mrqp
