#pragma once
// The score rules as plain functions (the World applies them; tests and the HUD read them).

#include <array>

#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"

namespace kumite {

/// Points for a hit closing at `speed` m/s: 0 below ScoreParams::hit_speed_min, then
/// rising linearly from points_min to points_max at hit_speed_full, rounded, capped.
int hitPoints(const ScoreParams& rules, double speed);

/// Points for a hit closing at `speed` by a hand whose previous scoring hit was
/// `frames_since_last` frames ago (negative: none): hitPoints(speed), scaled by
/// (frames_since_last / recovery_frames)^recovery_power while the hand is still recovering
/// (at least points_min). Timing over volume: a hand hitting again at once scores little,
/// and with a power above 1 quick hits score less in total than one well-timed hit.
int hitPoints(const ScoreParams& rules, double speed, int frames_since_last);

/// The frame hand `hand`'s recovery counts from, given its fighter's last scoring hit per
/// hand (`last_hit_frame`, -1 none): with ScoreParams::recovery_per_fighter the later of
/// both hands' (a fighter recovers from any of its hits), otherwise the hand's own; -1 none.
std::int32_t recoveryStart(const ScoreParams& rules, const std::array<std::int32_t, 2>& last_hit_frame, int hand);

/// The result after a frame given both scores: Running until one reaches points_to_win;
/// if both reach it on one frame, the higher score wins and equal scores draw.
MatchResult decideResult(const ScoreParams& rules, int score_first, int score_second);

}  // namespace kumite
