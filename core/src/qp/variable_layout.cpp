#include "mrqp/qp/variable_layout.hpp"

#include <fmt/format.h>

namespace mrqp {

int VariableLayout::addBlock(VariableBlock::Kind kind, int owner, int size, std::string name,
                             std::vector<std::string> columnNames) {
  VariableBlock b;
  b.kind = kind;
  b.owner = owner;
  b.offset = size_;
  b.size = size;
  b.name = std::move(name);
  b.columnNames = std::move(columnNames);
  b.columnNames.resize(static_cast<std::size_t>(size));
  blocks_.push_back(std::move(b));
  size_ += size;
  ++version_;
  return static_cast<int>(blocks_.size()) - 1;
}

void VariableLayout::clear() {
  blocks_.clear();
  size_ = 0;
  ++version_;
}

std::optional<int> VariableLayout::accelerationBlock(int entity) const {
  for (std::size_t i = 0; i < blocks_.size(); ++i)
    if (blocks_[i].kind == VariableBlock::Kind::Acceleration && blocks_[i].owner == entity)
      return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> VariableLayout::forceBlock(int contact) const {
  for (std::size_t i = 0; i < blocks_.size(); ++i)
    if (blocks_[i].kind == VariableBlock::Kind::ContactForce && blocks_[i].owner == contact)
      return static_cast<int>(i);
  return std::nullopt;
}

std::string VariableLayout::columnName(int col) const {
  for (const VariableBlock& b : blocks_)
    if (col >= b.offset && col < b.offset + b.size) {
      const std::string& c = b.columnNames[static_cast<std::size_t>(col - b.offset)];
      return c.empty() ? fmt::format("{}[{}]", b.name, col - b.offset)
                       : fmt::format("{}.{}", b.name, c);
    }
  return fmt::format("x[{}]", col);
}

}  // namespace mrqp
