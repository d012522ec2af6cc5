#include "wolf/falcon/best_response_iteration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wolf {
namespace {

// The player whose best response is taken next: the largest relative gap
// above the tolerance among the solved best responses; -1 if none.
int next_mover(const std::vector<NashGap>& gaps, const BestResponseSettings& s) {
  int mover = -1;
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    const NashGap& g = gaps[i];
    const bool usable = succeeded(g.status) && !g.best_response.U.empty();
    if (usable && g.relative_gap > s.tolerance &&
        (mover < 0 || g.relative_gap > gaps[mover].relative_gap))
      mover = static_cast<int>(i);
  }
  return mover;
}

}  // namespace

double largest_relative_gap(const std::vector<NashGap>& gaps) {
  double largest = -std::numeric_limits<double>::infinity();
  for (const NashGap& g : gaps) {
    if (std::isnan(g.relative_gap)) return g.relative_gap;
    largest = std::max(largest, g.relative_gap);
  }
  return largest;
}

const char* to_string(BestResponseOutcome outcome) {
  switch (outcome) {
    case BestResponseOutcome::kCertified:
      return "certified";
    case BestResponseOutcome::kStuck:
      return "stuck";
    case BestResponseOutcome::kRoundLimit:
      return "round_limit";
  }
  return "unknown";
}

BestResponseIteration iterate_best_responses(GameEvaluator& evaluator, const GameTrajectory& start,
                                             std::vector<NashGap> gaps, const IpoptOptions& options,
                                             const BestResponseSettings& settings) {
  BestResponseIteration it;
  it.point = start;
  for (int round = 0;; ++round) {
    if (largest_relative_gap(gaps) <= settings.tolerance) {
      it.outcome = BestResponseOutcome::kCertified;
      break;
    }
    if (round == settings.max_rounds) {
      it.outcome = BestResponseOutcome::kRoundLimit;
      break;
    }
    const int mover = next_mover(gaps, settings);
    if (mover < 0) {
      it.outcome = BestResponseOutcome::kStuck;
      break;
    }
    BestResponseRound r;
    r.player = mover;
    r.relative_gap = gaps[mover].relative_gap;
    it.point = std::move(gaps[mover].best_response);
    for (int i = 0; i < evaluator.game().layout.players(); ++i)
      r.costs.push_back(evaluator.player_cost(i, it.point));
    gaps = nash_certificate(evaluator, it.point, options);
    r.largest_relative_gap = largest_relative_gap(gaps);
    it.rounds.push_back(std::move(r));
  }
  it.gaps = std::move(gaps);
  return it;
}

}  // namespace wolf
