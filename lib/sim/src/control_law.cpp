#include "wolf/sim/control_law.hpp"

#include <algorithm>
#include <stdexcept>

namespace wolf {

PiecewiseConstantControl::PiecewiseConstantControl(int control_dim, std::vector<Segment> segments)
    : control_dim_(control_dim), segments_(std::move(segments)) {
  std::sort(segments_.begin(), segments_.end(),
            [](const Segment& a, const Segment& b) { return a.t_start_s < b.t_start_s; });
  for (std::size_t j = 0; j < segments_.size(); ++j) {
    const Segment& s = segments_[j];
    if (s.u.size() != control_dim) throw std::invalid_argument("segment control has wrong size");
    if (!(s.t_end_s > s.t_start_s)) throw std::invalid_argument("segment must end after it starts");
    if (j > 0 && s.t_start_s < segments_[j - 1].t_end_s)
      throw std::invalid_argument("control segments overlap");
  }
}

void PiecewiseConstantControl::control(double t, const VecRef&, VecOut u) const {
  for (const auto& s : segments_) {
    if (t >= s.t_start_s && t < s.t_end_s) {
      u = s.u;
      return;
    }
  }
  u.setZero();
}

std::vector<double> PiecewiseConstantControl::breakpoints() const {
  std::vector<double> times;
  for (const auto& s : segments_) {
    times.push_back(s.t_start_s);
    times.push_back(s.t_end_s);
  }
  return times;
}

}  // namespace wolf
