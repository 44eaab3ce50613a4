#pragma once
// Hit effects, the study's most asked-for addition: a burst of sparks at the impact, the
// points popping up there, and a short flash of the screen; and "blocked" over a fist that
// struck an arm (its punch is over). Render state only: they run in wall time and never touch
// the match.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "client/palette.h"
#include "kumite/sim/match_state.h"

namespace kumite::client {

/// One spark.
struct Particle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double age = 0, life = 1;  ///< s
  Rgb colour;
};

/// The points of a hit, floating up from where it landed (0 points: "blocked").
struct Popup {
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< world point it rises from
  int points = 0;
  Rgb colour;
  double age = 0, life = 1.4;  ///< s
  /// Height above the anchor, m, at the current age.
  double rise() const { return 0.08 + 0.25 * age / life; }
  /// Opacity in [0, 1] at the current age.
  double alpha() const;
};

/// The effects in flight.
class Effects {
 public:
  /// Starts the effects of a hit of `points` at `where`; `seed` makes the sparks repeatable.
  void hit(const Eigen::Vector3d& where, int points, const Rgb& spark, const Rgb& text, std::uint64_t seed);
  /// Shows "blocked" rising from `where`, a fist that struck an arm.
  void blocked(const Eigen::Vector3d& where, const Rgb& text);
  /// Ages everything by `wall_seconds` and drops what has faded.
  void update(double wall_seconds);
  /// Drops everything (a new match).
  void clear();

  /// The sparks.
  const std::vector<Particle>& particles() const { return particles_; }
  /// The points popups.
  const std::vector<Popup>& popups() const { return popups_; }
  /// Opacity of the screen flash, in [0, 1].
  double flash() const { return flash_; }

 private:
  std::vector<Particle> particles_;
  std::vector<Popup> popups_;
  double flash_ = 0;
};

/// Which hands were blocked since the last look: the client sees states at its own pace, so it
/// remembers each hand's last blocked frame (the first state it sees, and a state from an
/// earlier frame, a new match or a replay, start the memory afresh).
class BlockWatch {
 public:
  /// The (fighter, hand) pairs blocked between the last state seen and `state`.
  std::vector<std::pair<int, int>> update(const MatchState& state);

 private:
  std::uint32_t frame_ = UINT32_MAX;  // the last state's frame (none yet: any state is fresh)
  std::array<std::array<std::int32_t, 2>, 2> seen_{{{-1, -1}, {-1, -1}}};
};

}  // namespace kumite::client
