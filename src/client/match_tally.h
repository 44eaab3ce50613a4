#pragma once
// What the match summary counts while a match runs: every scoring hit once (an instant
// replay shows the same hits again and they are not counted twice), by fighter, target and
// hand, and the score of both fighters over match time for the summary's chart. Fed from the
// session's Hit events, so it works the same for local and network matches.

#include <cstdint>
#include <optional>
#include <set>
#include <vector>

#include "kumite/sim/world.h"

namespace kumite::client {

/// Hits and points of one hand on one target.
struct HandTally {
  int hits = 0;
  int points = 0;
};

/// Both scores at one frame (a step of the chart).
struct ScorePoint {
  std::uint32_t frame = 0;
  int first = 0;   ///< fighter 0's points
  int second = 0;  ///< fighter 1's points
};

/// The hits of the match being played.
class MatchTally {
 public:
  /// Forgets everything (a new match).
  void reset();
  /// Counts `hit`; false (nothing counted) when that hit (frame, fighter, hand) was counted already.
  bool add(const Hit& hit);
  /// The match has reached `frame` (the chart's time axis runs to the newest one).
  void reached(std::uint32_t frame);

  /// Hits and points of `fighter`'s `hand` (0 left, 1 right) on `target` (Head or Chest).
  HandTally of(int fighter, HitTarget target, int hand) const;
  /// `fighter`'s points from the hits counted.
  int points(int fighter) const;
  /// The hit that scored most (the faster one among equals; the earlier among those); none before any hit.
  std::optional<Hit> strongest() const;
  /// Both scores from frame 0, one step per hit, ending at the newest frame reached.
  std::vector<ScorePoint> timeline() const;
  /// The newest frame reached or hit.
  std::uint32_t lastFrame() const { return last_frame_; }
  /// The hits counted, in frame order.
  const std::vector<Hit>& hits() const { return hits_; }

 private:
  std::vector<Hit> hits_;
  std::set<std::uint64_t> seen_;  // (frame, fighter, hand) of every hit counted
  std::uint32_t last_frame_ = 0;
};

}  // namespace kumite::client
