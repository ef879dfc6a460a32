#pragma once
/// @file
/// Where each group of QP variables lives in the vector x.

#include <optional>
#include <string>
#include <vector>

namespace mrqp {

/// One contiguous group of variables.
struct VariableBlock {
  /// Accelerations of an entity (its nv), or generator weights of a contact's forces.
  enum class Kind { Acceleration, ContactForce };
  Kind kind = Kind::Acceleration;
  int owner = -1;    ///< Entity index (Acceleration) or contact index (ContactForce).
  int offset = 0;    ///< First column in x.
  int size = 0;      ///< Number of columns.
  std::string name;  ///< e.g. "robot", "LeftFoot/ground".
  std::vector<std::string> columnNames;  ///< One per column, for QP dumps and messages.
};

/// The variable layout of the QP for the current world: accelerations of every entity with
/// DoFs, then the force generator weights of every active contact. Rebuilt only when
/// entities or contacts change; tasks and constraints are then told their column ranges.
class VariableLayout {
 public:
  /// Appends a block and returns its index.
  int addBlock(VariableBlock::Kind kind, int owner, int size, std::string name,
               std::vector<std::string> columnNames = {});
  /// Removes every block.
  void clear();

  /// Total number of variables.
  int size() const { return size_; }
  const std::vector<VariableBlock>& blocks() const { return blocks_; }
  const VariableBlock& block(int i) const { return blocks_[static_cast<std::size_t>(i)]; }
  /// Index of the block of accelerations of `entity`, if it is in the QP.
  std::optional<int> accelerationBlock(int entity) const;
  /// Index of the force block of `contact`, if it is in the QP.
  std::optional<int> forceBlock(int contact) const;
  /// Name of column `col` ("robot.R_KNEE_P", "LeftFoot/ground.lambda3").
  std::string columnName(int col) const;
  /// Incremented by every change, so users can tell a stale layout.
  unsigned long version() const { return version_; }

 private:
  std::vector<VariableBlock> blocks_;
  int size_ = 0;
  unsigned long version_ = 0;
};

}  // namespace mrqp
