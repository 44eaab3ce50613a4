#pragma once
// A Bullet world built from a Model (Box2D's world/step API; MuJoCo's mj_step(m, d)).
// load(state); step(a, b) gives the same bytes whatever the World did before: every
// frame starts from the state alone, with Bullet's hidden caches reset.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "kumite/sim/action.h"
#include "kumite/sim/geometry.h"
#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"

namespace kumite {

/// A scoring hit that happened during a frame.
struct Hit {
  int fighter = 0;  ///< who scored (0 or 1)
  int hand = 0;     ///< 0 left, 1 right
  HitTarget target = HitTarget::None;
  double speed = 0;  ///< closing speed at impact, m/s
  int points = 0;
  std::uint32_t frame = 0;  ///< the frame stepped
};

/// What happened in one step.
struct FrameEvents {
  std::vector<Hit> hits;
  bool stepped = false;     ///< false when the match was already over
  bool match_over = false;  ///< the match ended in this frame
};

/// Pose of a bone in world coordinates (origin at its joint pivot).
struct BonePose {
  Eigen::Vector3d position;
  Eigen::Quaterniond orientation;
};

/// Velocity of a bone's centre of mass in world coordinates.
struct BoneVelocity {
  Eigen::Vector3d linear;
  Eigen::Vector3d angular;
};

/// Two bones of different fighters, or of one fighter, in contact now.
struct ContactPair {
  int fighter_a = 0, bone_a = 0;
  int fighter_b = 0, bone_b = 0;
  double distance = 0;  ///< signed, m (negative: penetration)
};

/// A ray-cast hit on a fighter's collision shape.
struct RayHit {
  int fighter = 0;
  int bone = 0;
  Eigen::Vector3d point;
  double fraction = 0;  ///< along the ray, 0..1
};

/// One fighter's motion through a run of frames, substep by substep: recorded by one World
/// (recordTrack, takeTrack) and followed in another (a World built with that fighter as its
/// track fighter), where the fighter then moves along it as a solid obstacle, with the track's
/// velocity, instead of being simulated. The planner's rollouts use it: the opponent's
/// predicted motion is simulated once per frame, not once per candidate.
struct FighterTrack {
  int fighter = 1;                ///< whose motion this is
  int substeps = 1;               ///< Bullet steps per frame when it was recorded
  std::uint32_t first_frame = 0;  ///< frame of the state it starts at
  int stride = 0;                 ///< doubles per entry
  /// Entry k * substeps + s is the state at the start of substep s of frame first_frame + k
  /// (entry 0: the state recording started at). Each entry: rail position, rail velocity,
  /// crouch position, joint_pos, joint_vel (FighterState's layout).
  std::vector<double> coords;
  /// Number of entries.
  int entries() const { return stride > 0 ? static_cast<int>(coords.size()) / stride : 0; }
};

/// How a World is built (Box2D's def structs): the defaults are the game's simulation; the
/// planner's rollout worlds change them. Neither option is used by any World whose states
/// are canonical.
struct WorldDef {
  /// 0 or 1: that fighter follows a track instead of being simulated (see followTrack); -1: none.
  int track_fighter = -1;
  /// With a track fighter: collide only the pairs a rollout of the other (planning) fighter
  /// needs: its arms against everything, its trunk (the bones that are no arm's) against its
  /// own arms only. Dropped: the track's bones against the planning fighter's trunk.
  bool needed_pairs_only = false;
};

/// A simulation of two fighters. Not copyable; make one per thread.
class World {
 public:
  /// Builds the Bullet world for `model` (which must outlive the World) in the initial state.
  /// With `track_fighter` 0 or 1, that fighter is not simulated: it follows the track given to
  /// followTrack (held still until then), pushes the other fighter and is not pushed back.
  explicit World(const Model& model, int track_fighter = -1);
  /// Builds the world `def` describes (throws std::invalid_argument for needed_pairs_only
  /// without a track fighter).
  World(const Model& model, const WorldDef& def);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Sets the whole simulation to `state` and resets every Bullet cache.
  void load(const MatchState& state);
  /// The current state (copies the physics out of Bullet).
  MatchState save() const;
  /// Steps one frame (Model substeps) with fighter 0 doing `a` and fighter 1 doing `b`.
  /// Does nothing once the match is over.
  FrameEvents step(const Action& a, const Action& b);

  /// Starts recording fighter `f`'s motion at the current state; every later step adds to it.
  void recordTrack(int f);
  /// The motion recorded since recordTrack; recording stops.
  FighterTrack takeTrack();
  /// The track fighter follows `track` from the next step on, looked up by frame and held at
  /// its last entry past the end. Throws std::invalid_argument if this World has no track
  /// fighter or `track` is another fighter's, or was recorded at other substeps.
  void followTrack(std::shared_ptr<const FighterTrack> track);

  /// The model this world was built from.
  const Model& model() const { return model_; }
  /// Frame number of the current state.
  std::uint32_t frame() const;
  /// Result of the current state.
  MatchResult result() const;
  /// Score of fighter `f`.
  int score(int f) const;

  /// Pose of `bone` of fighter `f`.
  BonePose bonePose(int f, int bone) const;
  /// Velocity of `bone` of fighter `f` (at its centre of mass).
  BoneVelocity boneVelocity(int f, int bone) const;
  /// Centre of mass of `bone` of fighter `f`, world coordinates.
  Eigen::Vector3d boneCenter(int f, int bone) const;
  /// The collision capsule of `bone` of fighter `f`, world coordinates.
  Capsule boneCapsule(int f, int bone) const;
  /// Centre of hand `h` (0 left, 1 right) of fighter `f`.
  Eigen::Vector3d handPosition(int f, int h) const;
  /// Rail position of fighter `f`.
  double railPosition(int f) const;
  /// Crouch position of fighter `f`: its pelvis below (negative) or above standing, m.
  double crouchPosition(int f) const;
  /// Where fighter `f`'s pelvis is in its own frame relative to standing at rail position 0:
  /// (rail position, 0, crouch position). Points that move with the fighter add it.
  Eigen::Vector3d pelvisOffset(int f) const;
  /// The world transform of fighter `f`'s frame standing at rail position 0 (x towards the opponent).
  Eigen::Isometry3d fighterFrame(int f) const;
  /// Bone pairs in contact (distance ≤ 0) after the last step.
  std::vector<ContactPair> contacts() const;
  /// First fighter shape hit by the ray from `from` to `to`, if any.
  std::optional<RayHit> rayCast(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;
  /// Largest |joint speed| of fighter `f` (rad/s), for detecting exploded rollouts.
  double maxJointSpeed(int f) const;

 private:
  struct Impl;
  const Model& model_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kumite
