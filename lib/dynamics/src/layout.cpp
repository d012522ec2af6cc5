#include "wolf/dynamics/layout.hpp"

namespace wolf {

VectorLayout::VectorLayout(std::vector<VectorBlock> blocks) : blocks_(std::move(blocks)) {
  for (const auto& b : blocks_) size_ += b.size;
}

int VectorLayout::offset_of(const std::string& name) const {
  int offset = 0;
  for (const auto& b : blocks_) {
    if (b.name == name) return offset;
    offset += b.size;
  }
  return -1;
}

VectorLayout VectorLayout::concatenated(const VectorLayout& other) const {
  std::vector<VectorBlock> blocks = blocks_;
  blocks.insert(blocks.end(), other.blocks_.begin(), other.blocks_.end());
  return VectorLayout(std::move(blocks));
}

std::vector<std::string> VectorLayout::column_names() const {
  std::vector<std::string> names;
  for (const auto& b : blocks_)
    for (int i = 0; i < b.size; ++i) names.push_back(b.name + "[" + std::to_string(i) + "]");
  return names;
}

std::vector<std::string> VectorLayout::column_units() const {
  std::vector<std::string> units;
  for (const auto& b : blocks_)
    for (int i = 0; i < b.size; ++i) units.push_back(b.unit);
  return units;
}

}  // namespace wolf
