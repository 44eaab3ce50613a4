#pragma once
// What a player sees of a match: the bones on the screen, where they are and how they move.
// The AI commander decides from this alone (DESIGN.md: it perceives what a player perceives,
// never the opponent's tasks), so a Screen has no field a task could leak through: it is
// made from the simulated state only.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "kumite/sim/world.h"

namespace kumite {

/// One fighter as drawn: every bone's joint pivot, centre and velocity, and the points a
/// player aims at or watches (hands, head, top of the chest).
struct SeenFighter {
  std::vector<Eigen::Vector3d> pivot;                  ///< per bone: joint pivot, world
  std::vector<Eigen::Vector3d> center;                 ///< per bone: centre of mass, world
  std::vector<Eigen::Vector3d> velocity;               ///< per bone: linear velocity of the centre, world
  std::array<Eigen::Vector3d, 2> hand;                 ///< hand centres, [0] left
  std::array<Eigen::Vector3d, 2> hand_velocity;        ///< their velocities
  Eigen::Vector3d head = Eigen::Vector3d::Zero();      ///< head centre (a head punch's point)
  Eigen::Vector3d chest = Eigen::Vector3d::Zero();     ///< top of the chest capsule (a chest punch's point)
  std::array<std::int32_t, 2> last_hit_frame{-1, -1};  ///< per hand: frame of its last scoring hit (the HUD shows hits), -1 none

  /// The point a punch at `target` aims for (control/costs.h punchPoint, as seen).
  const Eigen::Vector3d& point(HitTarget target) const { return target == HitTarget::Head ? head : chest; }
};

/// Both fighters at one frame, as the renderer shows them.
struct Screen {
  std::uint32_t frame = 0;
  std::array<SeenFighter, 2> fighters;

  /// The screen of the state `world` is in.
  static Screen of(const World& world);
};

}  // namespace kumite
