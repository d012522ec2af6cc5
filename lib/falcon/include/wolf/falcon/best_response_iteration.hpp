#pragma once
// Best-response iteration (Gauss-Seidel) from a candidate equilibrium: an
// independent look at what FALCON's fixed point is. Each round certifies the
// current point (nash_certificate) and moves the player with the largest
// relative Nash gap above `tolerance` to its best response, the others held.
// It stops when every gap is within `tolerance` (a certified equilibrium,
// reached from the candidate), when no player's best response can be taken
// (Ipopt did not solve its problem), or after `max_rounds` moves. A best
// response keeps the mover's own constraints (its private rows, the shared
// ones, its dynamics and bounds) and may break another player's private row
// that reads it: that player's next best response must restore it. Best
// responses need not converge: on a game without a pure equilibrium near the
// candidate they cycle, and the rounds show it.
#include <string>
#include <vector>

#include "wolf/falcon/nash_certificate.hpp"

namespace wolf {

struct BestResponseSettings {
  int max_rounds = 0;
  double tolerance = 1e-6;  // on every player's relative gap
};

struct BestResponseRound {
  int player = -1;                    // who moved
  double relative_gap = 0.0;          // the mover's relative gap before its move
  std::vector<double> costs;          // every player's cost after the move
  double largest_relative_gap = 0.0;  // of the certificate after the move
};

enum class BestResponseOutcome { kCertified, kStuck, kRoundLimit };
const char* to_string(BestResponseOutcome outcome);

struct BestResponseIteration {
  BestResponseOutcome outcome = BestResponseOutcome::kRoundLimit;
  std::vector<BestResponseRound> rounds;
  GameTrajectory point;       // where the iteration stopped
  std::vector<NashGap> gaps;  // the certificate of `point`
};

// The largest of the players' relative gaps (NaN if any is NaN: a failed
// best response certifies nothing).
double largest_relative_gap(const std::vector<NashGap>& gaps);

// `gaps`: the certificate of `start` (nash_certificate with the same options).
BestResponseIteration iterate_best_responses(GameEvaluator& evaluator, const GameTrajectory& start,
                                             std::vector<NashGap> gaps, const IpoptOptions& options,
                                             const BestResponseSettings& settings);

}  // namespace wolf
