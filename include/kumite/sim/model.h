#pragma once
// The constant model of a match (MuJoCo's mjModel): the character and every parameter,
// loaded once from data/, validated, and hashed. Nothing here changes while a match runs.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace kumite {

/// Number of actuated joint degrees of freedom of a fighter (the paper's 16).
inline constexpr int kActuatedDof = 16;

/// How a bone is attached to its parent.
enum class JointType : std::uint8_t {
  Rail,   ///< the root: slides along the fighter's forward axis (the W/S rail)
  Ball,   ///< 3 DOF; targets are a rotation vector in the parent bone's frame
  Hinge,  ///< 1 DOF about `axis`
};

/// Number of actuated DOF of a joint type (the rail is driven by the rail command instead).
int actuatedDof(JointType type);

/// One bone: a capsule on a joint. Frames: each bone's frame has its origin at its joint
/// pivot and, at zero joint angles, the orientation of the fighter's frame
/// (x forward towards the opponent, y to the fighter's left, z up).
struct Bone {
  std::string name;  ///< unique name; roles use pelvis, torso, head, hand_l, hand_r
  int parent = -1;   ///< index of the parent bone, -1 for the rail root
  JointType joint = JointType::Rail;
  Eigen::Vector3d pivot{0, 0, 0};         ///< joint pivot in the parent bone's frame (root: fighter frame)
  Eigen::Vector3d axis{1, 0, 0};          ///< hinge axis in the bone frame (unit)
  Eigen::Vector3d capsule_from{0, 0, 0};  ///< capsule segment start, bone frame; parallel to an axis
  Eigen::Vector3d capsule_to{0, 0, 0};    ///< capsule segment end, bone frame
  double radius = 0;                      ///< capsule radius, m
  double mass = 0;                        ///< kg
  // Actuated joints only (Ball: 3 values, Hinge: first value).
  std::array<double, 3> lower{};  ///< joint limit, rad
  std::array<double, 3> upper{};  ///< joint limit, rad
  std::array<double, 3> guard{};  ///< target in the default martial-arts guard pose, rad
  // Actuator gains per DOF: for a ball joint along the child bone's frame axes (x, y, z),
  // so the twist about a limb's long axis, which moves little inertia, gets its own gain.
  std::array<double, 3> kp{};          ///< actuator stiffness, N·m/rad
  std::array<double, 3> kd{};          ///< actuator damping, N·m·s/rad
  std::array<double, 3> torque_max{};  ///< actuator torque limit, N·m
  int first_dof = -1;                  ///< index of this joint's first value in Action::target (-1: not actuated)

  /// Centre of mass in the bone frame (capsule midpoint).
  Eigen::Vector3d com() const { return 0.5 * (capsule_from + capsule_to); }
  /// Principal moments of inertia about the COM, bone-frame axes (solid capsule).
  Eigen::Vector3d inertia() const;
  /// Index (0,1,2) of the bone-frame axis the capsule lies along.
  int capsuleAxis() const;
};

/// The rail the pelvis slides on, in the fighter's forward direction.
struct Rail {
  double lower = 0;            ///< m, behind the start position (negative)
  double upper = 0;            ///< m, towards the opponent
  double speed_max = 0;        ///< m/s, the rail command's full scale
  double gain = 0;             ///< N per m/s of velocity error
  double force_max = 0;        ///< N
  double limit_stiffness = 0;  ///< N/m beyond a rail limit
  double limit_damping = 0;    ///< N·s/m beyond a rail limit
};

/// The pelvis's vertical travel (ducking), ours: the whole fighter is lowered and raised
/// under the rail by the crouch command. It moves kinematically (the body does not feel
/// its acceleration, contacts do not push it), with a limited speed and acceleration.
struct Crouch {
  double lower = 0;      ///< m, the lowest pelvis offset below standing (negative)
  double upper = 0;      ///< m, the highest (0: standing)
  double speed_max = 0;  ///< m/s, the crouch command's full scale
  double accel_max = 0;  ///< m/s², how fast the vertical speed follows the command
};

/// The paper's Appendix table (units converted to SI and radians).
struct PaperParams {
  double dt = 1.0 / 30;                ///< frame time, s
  double tau_max_task = 0.5;           ///< s
  double tau_horizon = 0.6;            ///< s
  double tau_opponent_horizon = 0.15;  ///< s
  int n_cmaes_updates = 4;
  int n_population = 16;
  int n_last_best = 3;
  int n_default_pose = 3;
  int n_spline_points = 3;
  double sigma_pose = 0;             ///< rad (20°)
  double sigma_move = 0.02;          ///< m
  double sigma_hand_velocity = 2.5;  ///< m/s
  double sigma_hand_relax = 0.01;    ///< m
};

/// Physics settings (ours: the paper used ODE and does not give them).
struct PhysicsParams {
  int substeps = 4;  ///< fixed Bullet steps per frame
  int solver_iterations = 10;
  double gravity = -9.81;            ///< m/s², along z
  double start_distance = 1.0;       ///< m between the two pelvises at rail position 0
  double joint_limit_stiffness = 0;  ///< limit torque per rad beyond a limit, as a multiple of kp
  double joint_limit_damping = 0;    ///< limit damping, as a multiple of kd
  double max_joint_speed = 0;        ///< rad/s; Bullet clamps joint speeds above this
  double friction = 0.5;             ///< contact friction between fighters
};

/// Hit and score rules.
struct ScoreParams {
  double hit_speed_min = 0;   ///< m/s closing speed below which a touch does not score
  double hit_speed_full = 0;  ///< m/s closing speed that scores points_max
  int points_min = 1;
  int points_max = 10;
  int points_to_win = 100;
  double contact_distance = 0;        ///< m: closer than this, hand and target touch
  double separation_distance = 0;     ///< m: farther than this, the hand has separated
  int recovery_frames = 0;            ///< a hit this many frames or fewer after the previous one scores in proportion (0: off)
  bool recovery_per_fighter = false;  ///< recovery counts from the fighter's last hit with either hand (false: the same hand's)
  double recovery_power = 1;          ///< a recovering hit scores points * (frames since / recovery_frames)^recovery_power
  double recovery_torque = 1;  ///< the arm whose hand scored starts at this share of its torque limits, rising linearly to 1 at
                               ///< recovery_frames (1: off)
};

/// Hits on arms (ours, from the paper's "Further suggestions"): a hard hit on an upper arm or
/// forearm weakens that whole arm (shoulder, elbow and wrist) for a while. No points.
struct ArmHitParams {
  double speed_min = 0;      ///< m/s closing speed of the opponent's hand at which an arm hit is hard
  double torque_factor = 1;  ///< the weakened arm's torque limits are multiplied by this
  int frames = 0;            ///< frames the arm stays weakened after the hit (0: the rule is off)
  double block_speed_min = 0;  ///< m/s: a hand striking any bone of the opponent's arm this fast is blocked (0: never)
};

/// The planner's own settings: what the paper leaves undefined, chosen and documented in
/// data/params.kv [planner].
struct PlannerParams {
  double punch_speed = 7.0;            ///< m/s: desired hand speed towards the target before a hit
  double punch_power_min = 1000;       ///< PunchPower at the weakest scoring hit (the paper's range)
  double punch_power_max = 3000;       ///< PunchPower at hit_speed_full and above
  double sigma_time = 0.1;             ///< s: σ of knot intervals (seeding and CMA-ES scaling)
  double min_interval = 1.0 / 30;      ///< s: shortest knot interval
  double max_interval = 0.6;           ///< s: longest knot interval
  double cmaes_sigma_punch = 0.4;      ///< CMA-ES step size when a Punch starts, in units of σ_Pose / σ_time
  double cmaes_sigma_move = 0.1;       ///< the same when a Move starts (set by the [rollouts] configuration)
  double cmaes_sigma_null = 0.5;       ///< the same at the start and when tasks end
  double hand_relax_sigma_scale = 10;  ///< multiplies σ_HandRelaxPosition in the punch cost
  double sigma_path = 0.03;            ///< m: σ of a curved punch's fist off its path (path-following cost)
  double path_lookahead = 0.1;         ///< m: a curved punch's fist heads for the path point this far ahead of its nearest one
  double cmaes_rate_scale = 1.0;       ///< multiplies the tutorial's c_1 and c_μ
  bool cmaes_diagonal = false;         ///< learn only the diagonal of C
  int explode_frames = 3;              ///< rollout frames at the joint speed clamp that mark an explosion
  int rollout_substeps = 2;            ///< Bullet steps per frame in the planner's rollouts (its own model of the world)
  int rollout_solver_iterations = 4;   ///< constraint solver iterations in the planner's rollouts
  bool rollout_opponent_track =
      true;  ///< rollouts move the opponent along one predicted track (World's track fighter) instead of simulating it
  bool rollout_needed_pairs = false;  ///< rollouts collide only the pairs a planning fighter needs (WorldDef::needed_pairs_only)
  int rollout_population = 16;   ///< candidates per generation (the paper's n_Population unless a [rollouts] section says less)
  double rollout_horizon = 0.6;  ///< s simulated per rollout (the paper's τ_Horizon unless a [rollouts] section says less)
  bool inject_shifted_best_every =
      false;                          ///< the unperturbed shifted best is a candidate in every generation (false: the first only)
  std::string rollouts = "baseline";  ///< name of the [rollouts NAME] section these rollout_* values came from
};

/// One named [rollouts NAME] section of params.kv: how the planner's rollouts simulate and
/// how many it runs. [planner] rollouts = NAME selects the one the game uses; the others stay
/// for comparison (kumite-bench tradeoff runs them all).
struct RolloutConfig {
  std::string name;
  int substeps = 2;            ///< Bullet steps per frame
  int solver_iterations = 4;   ///< constraint solver iterations
  bool opponent_track = true;  ///< opponent = track (true) or simulate
  bool needed_pairs = false;   ///< collisions = needed (true) or all
  int population = 16;         ///< candidates per generation
  double horizon = 0.6;        ///< s simulated per rollout (the plan still spans τ_Horizon)
  double sigma_move = 0.1;     ///< CMA-ES step size when a Move starts (PlannerParams::cmaes_sigma_move)
};

/// One difficulty level of the AI commander.
struct AiLevel {
  int generations = 4;        ///< planner generations per frame
  int reaction_frames = 3;    ///< frames before it reacts to an incoming punch
  int punch_interval = 20;    ///< frames between its punches (at least)
  double block_chance = 0.5;  ///< probability that it blocks an incoming punch
  double cover_chance = 0.0;  ///< probability that a free hand holds a cover over the next 15 frames
  double home_gap = 0.9;      ///< m between the pelvises it holds between attacks
  double strike_gap = 0.76;   ///< m between the pelvises it steps in to when it strikes
  int counter_wait = 0;     ///< frames it waits at home for the opponent to throw before it attacks anyway (0: attacks when due)
  double strike_cover = 0;  ///< probability that, per attack, its free hand covers while the other strikes
  double duck_chance = 0;   ///< probability that it ducks under an incoming head punch it does not block (ai_duck.h)
};

/// Everything constant about a match: character, rail, crouch and parameters.
struct Model {
  std::vector<Bone> bones;  ///< parents before children; bones[0] is the rail root
  Rail rail;
  Crouch crouch;
  PaperParams paper;
  PhysicsParams physics;
  ScoreParams score;
  ArmHitParams arm_hit;
  PlannerParams planner;
  std::array<AiLevel, 3> ai;                   ///< AI levels 1, 2, 3
  std::vector<RolloutConfig> rollout_configs;  ///< every [rollouts NAME] section, in file order
  std::filesystem::path data_dir;              ///< where it was loaded from (not hashed)

  int pelvis = -1, torso = -1, head = -1;  ///< role bone indices
  std::array<int, 2> hand{-1, -1};         ///< hand bone index, [0] left, [1] right

  /// Index of the named bone, or -1.
  int boneIndex(const std::string& name) const;
  /// Joint coordinates stored per fighter (4 per ball joint: a quaternion; 1 per hinge).
  int jointCoordCount() const;
  /// The guard pose as actuator targets.
  std::array<double, kActuatedDof> guardTargets() const;
  /// This model with the rollout configuration `name` in planner.rollout_*; throws
  /// std::invalid_argument if params.kv has no [rollouts name].
  Model withRollouts(const std::string& name) const;
  /// 64-bit hash of every parsed value (the network handshake compares it).
  std::uint64_t hash() const;
  /// 64-bit hash of the values the simulation steps on (character, rail, physics, score
  /// rules): state bytes carry it, so tuning the planner or the AI does not change them.
  std::uint64_t simulationHash() const;
};

/// The data folder without --data: PREFIX/share/kumite/data installed, else the checkout's data/.
std::filesystem::path defaultDataDir();

/// Loads and validates `dir`/character.kv and `dir`/params.kv. Throws DataError naming the
/// file, the field and the problem for anything missing, malformed or inconsistent.
Model loadModel(const std::filesystem::path& dir);

}  // namespace kumite
