#include "kumite/sim/scoring.h"

#include <algorithm>
#include <cmath>

namespace kumite {

int hitPoints(const ScoreParams& rules, double speed) {
  if (!(speed >= rules.hit_speed_min)) return 0;
  const double t = std::min(1.0, (speed - rules.hit_speed_min) / (rules.hit_speed_full - rules.hit_speed_min));
  const double p = rules.points_min + (rules.points_max - rules.points_min) * t;
  return std::clamp(static_cast<int>(std::lround(p)), rules.points_min, rules.points_max);
}

int hitPoints(const ScoreParams& rules, double speed, int frames_since_last) {
  const int full = hitPoints(rules, speed);
  if (full == 0 || rules.recovery_frames <= 0 || frames_since_last < 0 || frames_since_last >= rules.recovery_frames) return full;
  const double share = std::pow(static_cast<double>(frames_since_last) / rules.recovery_frames, rules.recovery_power);
  return std::max(rules.points_min, static_cast<int>(std::lround(full * share)));
}

std::int32_t recoveryStart(const ScoreParams& rules, const std::array<std::int32_t, 2>& last_hit_frame, int hand) {
  if (rules.recovery_per_fighter) return std::max(last_hit_frame[0], last_hit_frame[1]);
  return last_hit_frame[static_cast<std::size_t>(hand)];
}

MatchResult decideResult(const ScoreParams& rules, int score_first, int score_second) {
  const bool a = score_first >= rules.points_to_win;
  const bool b = score_second >= rules.points_to_win;
  if (!a && !b) return MatchResult::Running;
  if (score_first > score_second) return MatchResult::FirstWins;
  if (score_second > score_first) return MatchResult::SecondWins;
  return MatchResult::Draw;
}

}  // namespace kumite
