#pragma once
// Sampled input disturbance of the truth simulation (the paper's runs: at
// most 3 % of the applied control).
//
// Process: time is cut into intervals of length interval_s from t = 0; on each
// interval j and for each control block b (e.g. thrust, torque) a direction
// e_jb is drawn once, uniformly in the unit ball ("random") or on the unit
// sphere ("worst_case": always at the bound). The disturbance is
//   d_b(t) = fraction |u_b(t)| e_jb,
// so |d_b| <= fraction |u_b| at every instant and d lies in the span of the
// control input. Draws come from a SplitMix64 stream seeded by (seed, agent
// index): the same seed gives the same numbers on every machine, whatever the
// thread count, and the agents' streams are independent.
#include <cstdint>
#include <vector>

#include "wolf/dynamics/layout.hpp"
#include "wolf/sim/control_law.hpp"

namespace wolf {

struct DisturbanceSettings {
  enum class Process { kRandom, kWorstCase };
  double fraction = 0.03;
  double interval_s = 10.0;
  Process process = Process::kRandom;
};

class SampledDisturbance final : public Disturbance {
 public:
  // Draws every interval's directions for [0, duration_s] up front.
  SampledDisturbance(const VectorLayout& controls, const DisturbanceSettings& settings,
                     std::uint64_t seed, int agent_index, double duration_s);

  void disturbance(double t, const VecRef& u, VecOut d) const override;
  std::vector<double> breakpoints() const override;

 private:
  VectorLayout controls_;
  DisturbanceSettings settings_;
  std::vector<Eigen::VectorXd> directions_;  // per interval: stacked unit-ball vectors per block
};

// Deterministic 64-bit generator (SplitMix64) and its uniform doubles in [0, 1).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

}  // namespace wolf
