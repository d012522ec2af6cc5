#pragma once
// Scratch whose shape changes from call to call (players and rows of
// different sizes): a rows x cols (or size) view of a buffer that is grown
// when too small and never shrunk, so that nothing allocates once it has
// held the largest shape.
#include <Eigen/Core>

namespace wolf {

inline Eigen::Map<Eigen::MatrixXd> view(Eigen::VectorXd& buffer, Eigen::Index rows,
                                        Eigen::Index cols) {
  if (buffer.size() < rows * cols) buffer.resize(rows * cols);
  return {buffer.data(), rows, cols};
}

inline Eigen::Map<Eigen::VectorXd> view(Eigen::VectorXd& buffer, Eigen::Index size) {
  if (buffer.size() < size) buffer.resize(size);
  return {buffer.data(), size};
}

}  // namespace wolf
