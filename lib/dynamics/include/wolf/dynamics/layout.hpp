#pragma once
// Named blocks of a state or control vector (e.g. r_H_m, v_H_m_s, sigma_BN).
// Used for YAML keys of initial states and control segments and for the
// `columns` / `units` attributes of HDF5 datasets.
#include <string>
#include <vector>

namespace wolf {

struct VectorBlock {
  std::string name;  // carries its unit suffix, e.g. "r_H_m"
  int size = 0;
  std::string unit;  // SI unit of every component, "1" when dimensionless
};

class VectorLayout {
 public:
  VectorLayout() = default;
  explicit VectorLayout(std::vector<VectorBlock> blocks);

  const std::vector<VectorBlock>& blocks() const { return blocks_; }
  int size() const { return size_; }
  // Offset of the block named `name` within the vector, or -1.
  int offset_of(const std::string& name) const;
  // Appends the blocks of `other` after those of this layout.
  VectorLayout concatenated(const VectorLayout& other) const;
  // One label per component, e.g. "r_H_m[0]".
  std::vector<std::string> column_names() const;
  std::vector<std::string> column_units() const;

 private:
  std::vector<VectorBlock> blocks_;
  int size_ = 0;
};

}  // namespace wolf
