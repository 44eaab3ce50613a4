#pragma once
// The canonical state of a match (GGPO's gamestate): everything that decides the future
// and nothing else. It serializes to versioned little-endian bytes; its hash is the
// FNV-1a 64 hash of those bytes. Planner, network and render state live elsewhere.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "kumite/sim/action.h"
#include "kumite/sim/model.h"

namespace kumite {

/// Which body part a hit landed on.
enum class HitTarget : std::uint8_t { None = 0, Head = 1, Chest = 2 };

/// How the match stands.
enum class MatchResult : std::uint8_t { Running = 0, FirstWins = 1, SecondWins = 2, Draw = 3 };

/// The result as reports and JSON spell it: running, first_wins, second_wins, draw.
const char* resultName(MatchResult r);

/// Hit bookkeeping of one hand.
struct HandState {
  bool touching = false;             ///< touching the opponent's head or chest; must separate before scoring again
  std::int32_t last_hit_frame = -1;  ///< frame of this hand's last scoring hit, -1 if none
  std::uint8_t last_hit_points = 0;  ///< points of that hit
  HitTarget last_hit_target = HitTarget::None;
  std::int32_t last_blocked_frame = -1;  ///< frame this hand last struck the opponent's arm hard enough to be blocked, -1 if never

  friend bool operator==(const HandState&, const HandState&) = default;
};

/// One fighter's part of the state.
struct FighterState {
  double rail_pos = 0;             ///< m along the rail, positive towards the opponent
  double rail_vel = 0;             ///< m/s
  double crouch_pos = 0;           ///< m: the pelvis below (negative) or above standing (Model::crouch)
  double crouch_vel = 0;           ///< m/s, positive up
  std::vector<double> joint_pos;   ///< Model::jointCoordCount() values: quaternion (x,y,z,w) per ball, angle per hinge
  std::vector<double> joint_vel;   ///< kActuatedDof values: ball angular velocity in the child frame, hinge rate
  Action action;                   ///< the action applied in the last frame (actuator targets)
  std::array<HandState, 2> hands;  ///< [0] left, [1] right
  /// Per arm ([0] left, [1] right): the first frame at which the arm has its full torque
  /// again after a hard hit on it (arm_hits.h); frames before it are stepped weakened. 0: never hit.
  std::array<std::int32_t, 2> arm_weak_until{0, 0};
  std::int32_t score = 0;
  std::uint16_t hits = 0;  ///< scoring hits so far

  friend bool operator==(const FighterState&, const FighterState&) = default;
};

/// The whole match at the start of frame `frame`.
struct MatchState {
  /// Version of the byte layout; bump it whenever the layout changes. 2: arm_weak_until;
  /// 3: the crouch (crouch_pos, crouch_vel, the action's crouch command);
  /// 4: each hand's last_blocked_frame.
  static constexpr std::uint16_t kVersion = 4;

  std::uint32_t frame = 0;
  double start_distance = 1.0;  ///< m between the pelvises at rail position 0
  MatchResult result = MatchResult::Running;
  std::array<FighterState, 2> fighters;  ///< [0] the first fighter (the host), [1] the second

  /// Little-endian bytes: magic "KMST", version, Model hash, then every field.
  std::vector<std::uint8_t> toBytes(const Model& model) const;
  /// Decodes bytes written by toBytes for the same Model; throws DecodeError on truncated,
  /// corrupted, wrong-version or wrong-model bytes.
  static MatchState fromBytes(std::span<const std::uint8_t> bytes, const Model& model);
  /// The layout version of state bytes (magic and version only are read), or -1 when
  /// `bytes` do not start like a match state.
  static int versionOf(std::span<const std::uint8_t> bytes);
  /// FNV-1a 64 hash of toBytes().
  std::uint64_t hash(const Model& model) const;

  friend bool operator==(const MatchState&, const MatchState&) = default;
};

/// Both fighters standing in the guard pose at rail position 0, `distance` apart (default: the model's).
MatchState initialState(const Model& model, double distance = 0);

/// Puts fighter state `f` at rest exactly in the pose given by joint `targets` (rad), its
/// action holding that pose; rail, crouch, score and hands are left as they are.
void setFighterPose(const Model& model, FighterState& f, const std::array<double, kActuatedDof>& targets);

/// A human-readable list of the fields where two states differ, with the largest difference
/// of each (for desync logs), e.g. "fighters[1].joint_vel: 3 values, max |diff| 1.2e-9".
std::vector<std::string> describeDifferences(const MatchState& a, const MatchState& b);

}  // namespace kumite
