// Loading, validating and hashing the Model.

#include "kumite/sim/model.h"

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include "kumite/sim/bytes.h"
#include "kumite/sim/errors.h"
#include "kumite/sim/hash.h"
#include "kv_file.h"

namespace kumite {
namespace {

using detail::KvFile;
using detail::KvSection;

constexpr double kDeg = std::numbers::pi / 180.0;

void requirePositive(const KvFile& f, const KvSection& s, const std::string& key, double v) {
  if (!(v > 0)) f.fail(s, key, "must be > 0, got " + std::to_string(v));
}

JointType parseJoint(const KvFile& f, const KvSection& s) {
  const std::string w = f.word(s, "joint");
  if (w == "rail") return JointType::Rail;
  if (w == "ball") return JointType::Ball;
  if (w == "hinge") return JointType::Hinge;
  f.fail(s, "joint", "must be rail, ball or hinge, got '" + w + "'");
}

Bone parseBone(const KvFile& f, const KvSection& s, const std::vector<Bone>& earlier) {
  Bone b;
  b.name = s.name;
  if (b.name.empty()) f.fail(s, "name", "[bone] needs a name: [bone NAME]");
  for (const auto& e : earlier)
    if (e.name == b.name) f.fail(s, "name", "bone name used twice");
  b.joint = parseJoint(f, s);
  const std::string parent = f.word(s, "parent");
  if (parent == "none") {
    b.parent = -1;
  } else {
    for (std::size_t i = 0; i < earlier.size(); ++i)
      if (earlier[i].name == parent) b.parent = static_cast<int>(i);
    if (b.parent < 0) f.fail(s, "parent", "'" + parent + "' is not a bone defined above this one");
  }
  if ((b.parent < 0) != (b.joint == JointType::Rail))
    f.fail(s, "joint", "the first bone (parent = none) must be the rail root, and only it");
  b.pivot = f.vec3(s, "pivot");
  b.capsule_from = f.vec3(s, "capsule_from");
  b.capsule_to = f.vec3(s, "capsule_to");
  b.radius = f.number(s, "radius");
  requirePositive(f, s, "radius", b.radius);
  b.mass = f.number(s, "mass");
  requirePositive(f, s, "mass", b.mass);
  const Eigen::Vector3d seg = b.capsule_to - b.capsule_from;
  int nonzero = 0;
  for (int i = 0; i < 3; ++i) nonzero += seg[i] != 0.0;
  if (nonzero != 1) f.fail(s, "capsule_to", "the capsule segment must be non-empty and parallel to one bone-frame axis");
  if (b.joint == JointType::Rail) return b;

  const int n = actuatedDof(b.joint);
  if (b.joint == JointType::Hinge) {
    b.axis = f.vec3(s, "axis");
    if (std::abs(b.axis.norm() - 1.0) > 1e-9) f.fail(s, "axis", "must be a unit vector");
  }
  const auto lo = f.numbers(s, "lower_deg", static_cast<std::size_t>(n));
  const auto hi = f.numbers(s, "upper_deg", static_cast<std::size_t>(n));
  const auto guard = f.numbers(s, "guard_deg", static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    b.lower[k] = lo[k] * kDeg;
    b.upper[k] = hi[k] * kDeg;
    b.guard[k] = guard[k] * kDeg;
    if (!(lo[k] < hi[k])) f.fail(s, "upper_deg", "value " + std::to_string(i + 1) + " must be above lower_deg");
    if (lo[k] < -180 || hi[k] > 180) f.fail(s, "upper_deg", "limits must lie within [-180, 180] degrees");
    if (guard[k] < lo[k] || guard[k] > hi[k])
      f.fail(s, "guard_deg", "value " + std::to_string(i + 1) + " lies outside the joint limits");
  }
  const auto kp = f.numbers(s, "kp", static_cast<std::size_t>(n));
  const auto kd = f.numbers(s, "kd", static_cast<std::size_t>(n));
  const auto tmax = f.numbers(s, "torque_max", static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
    b.kp[k] = kp[k];
    b.kd[k] = kd[k];
    b.torque_max[k] = tmax[k];
    if (!(kp[k] > 0)) f.fail(s, "kp", "values must be > 0");
    if (kd[k] < 0) f.fail(s, "kd", "values must be >= 0");
    if (!(tmax[k] > 0)) f.fail(s, "torque_max", "values must be > 0");
  }
  return b;
}

Rail parseRail(const KvFile& f, const KvSection& s) {
  Rail r;
  r.lower = f.number(s, "lower");
  r.upper = f.number(s, "upper");
  if (!(r.lower <= 0 && r.upper >= 0 && r.lower < r.upper))
    f.fail(s, "upper", "rail limits must satisfy lower <= 0 <= upper, lower < upper");
  r.speed_max = f.number(s, "speed_max");
  requirePositive(f, s, "speed_max", r.speed_max);
  r.gain = f.number(s, "gain");
  requirePositive(f, s, "gain", r.gain);
  r.force_max = f.number(s, "force_max");
  requirePositive(f, s, "force_max", r.force_max);
  r.limit_stiffness = f.number(s, "limit_stiffness");
  requirePositive(f, s, "limit_stiffness", r.limit_stiffness);
  r.limit_damping = f.number(s, "limit_damping");
  if (r.limit_damping < 0) f.fail(s, "limit_damping", "must be >= 0");
  return r;
}

Crouch parseCrouch(const KvFile& f, const KvSection& s, double pelvis_height) {
  Crouch c;
  c.lower = f.number(s, "lower");
  c.upper = f.number(s, "upper");
  if (!(c.lower <= 0 && c.upper >= 0 && c.lower < c.upper))
    f.fail(s, "upper", "crouch limits must satisfy lower <= 0 <= upper, lower < upper");
  if (c.lower <= -pelvis_height)
    f.fail(s, "lower", "must keep the pelvis above the floor (its pivot is " + std::to_string(pelvis_height) + " m up)");
  c.speed_max = f.number(s, "speed_max");
  requirePositive(f, s, "speed_max", c.speed_max);
  c.accel_max = f.number(s, "accel_max");
  requirePositive(f, s, "accel_max", c.accel_max);
  return c;
}

void loadCharacter(Model& m, const std::filesystem::path& path) {
  const KvFile f = KvFile::read(path);
  bool rail_seen = false;
  const KvSection* crouch = nullptr;
  for (const auto& s : f.sections()) {
    if (s.type.empty()) continue;  // leading keys, if any, are reported by rejectUnused
    if (s.type == "rail") {
      m.rail = parseRail(f, s);
      rail_seen = true;
    } else if (s.type == "crouch") {
      crouch = &s;
    } else if (s.type == "bone") {
      m.bones.push_back(parseBone(f, s, m.bones));
    } else {
      throw DataError(path.string(), s.line, "", "unknown section [" + s.type + "]");
    }
  }
  if (!rail_seen) throw DataError(path.string(), 0, "rail", "missing section [rail]");
  if (!crouch) throw DataError(path.string(), 0, "crouch", "missing section [crouch]");
  if (m.bones.empty() || m.bones[0].joint != JointType::Rail)
    throw DataError(path.string(), 0, "bone", "the first bone must be the rail root (parent = none, joint = rail)");
  m.crouch = parseCrouch(f, *crouch, m.bones[0].pivot.z());
  int dof = 0;
  for (auto& b : m.bones) {
    if (b.joint == JointType::Rail) continue;
    b.first_dof = dof;
    dof += actuatedDof(b.joint);
  }
  if (dof != kActuatedDof)
    throw DataError(path.string(), 0, "bone",
                    "the joints add up to " + std::to_string(dof) + " actuated DOF; Kumite's actions carry exactly " +
                        std::to_string(kActuatedDof));
  auto role = [&](const char* name) {
    const int i = m.boneIndex(name);
    if (i < 0) throw DataError(path.string(), 0, std::string("bone ") + name, "missing: this role is required");
    return i;
  };
  m.pelvis = role("pelvis");
  if (m.pelvis != 0) throw DataError(path.string(), 0, "bone pelvis", "must be the rail root");
  m.torso = role("torso");
  m.head = role("head");
  m.hand = {role("hand_l"), role("hand_r")};
  f.rejectUnused();
}

void loadParams(Model& m, const std::filesystem::path& path) {
  const KvFile f = KvFile::read(path);
  for (const auto& s : f.sections())
    if (!s.type.empty() && s.type != "paper" && s.type != "physics" && s.type != "score" && s.type != "arm_hit" &&
        s.type != "planner" && s.type != "ai" && s.type != "rollouts")
      throw DataError(path.string(), s.line, "", "unknown section [" + s.type + "]");
  const KvSection& p = f.section("paper");
  auto positive = [&](const KvSection& s, const char* key) {
    const double v = f.number(s, key);
    requirePositive(f, s, key, v);
    return v;
  };
  auto count = [&](const KvSection& s, const char* key, int lo, int hi) {
    const int v = f.integer(s, key);
    if (v < lo || v > hi)
      f.fail(s, key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
    return v;
  };
  PaperParams& a = m.paper;
  a.dt = positive(p, "dt");
  if (std::abs(a.dt - 1.0 / 30) > 1e-12) f.fail(p, "dt", "Kumite runs at 30 frames per second: dt must be 1/30");
  a.tau_max_task = positive(p, "tau_max_task_s");
  a.tau_horizon = positive(p, "tau_horizon_s");
  a.tau_opponent_horizon = positive(p, "tau_opponent_horizon_s");
  if (a.tau_opponent_horizon >= a.tau_horizon)
    f.fail(p, "tau_opponent_horizon_s", "must be shorter than tau_horizon_s (the paper: τ_OpponentHorizon < τ_Horizon)");
  a.n_cmaes_updates = count(p, "n_cmaes_updates", 1, 100);
  a.n_population = count(p, "n_population_size", 4, 1024);
  a.n_last_best = count(p, "n_last_best", 0, 1024);
  a.n_default_pose = count(p, "n_default_pose", 0, 1024);
  if (a.n_last_best + a.n_default_pose + 1 >= a.n_population)
    f.fail(p, "n_default_pose",
           "n_last_best + n_default_pose + 1 (the shifted best) must leave room for CMA-ES samples in n_population_size");
  a.n_spline_points = count(p, "n_spline_points", 2, 16);
  a.sigma_pose = positive(p, "sigma_pose_deg") * kDeg;
  a.sigma_move = positive(p, "sigma_move_cm") / 100.0;
  a.sigma_hand_velocity = positive(p, "sigma_hand_velocity");
  a.sigma_hand_relax = positive(p, "sigma_hand_relax_position_cm") / 100.0;

  const KvSection& ph = f.section("physics");
  PhysicsParams& y = m.physics;
  y.substeps = count(ph, "substeps", 1, 64);
  y.solver_iterations = count(ph, "solver_iterations", 1, 200);
  y.gravity = f.number(ph, "gravity");
  y.start_distance = positive(ph, "start_distance");
  y.joint_limit_stiffness = positive(ph, "joint_limit_stiffness");
  y.joint_limit_damping = f.number(ph, "joint_limit_damping");
  if (y.joint_limit_damping < 0) f.fail(ph, "joint_limit_damping", "must be >= 0");
  y.max_joint_speed = positive(ph, "max_joint_speed");
  y.friction = f.number(ph, "friction");
  if (y.friction < 0) f.fail(ph, "friction", "must be >= 0");

  const KvSection& sc = f.section("score");
  ScoreParams& z = m.score;
  z.hit_speed_min = positive(sc, "hit_speed_min");
  z.hit_speed_full = positive(sc, "hit_speed_full");
  if (z.hit_speed_full <= z.hit_speed_min) f.fail(sc, "hit_speed_full", "must be above hit_speed_min");
  z.points_min = count(sc, "points_min", 1, 1000);
  z.points_max = count(sc, "points_max", 1, 1000);
  if (z.points_max < z.points_min) f.fail(sc, "points_max", "must be >= points_min");
  z.points_to_win = count(sc, "points_to_win", 1, 1000000);
  z.contact_distance = f.number(sc, "contact_distance");
  z.separation_distance = positive(sc, "separation_distance");
  if (z.separation_distance <= z.contact_distance) f.fail(sc, "separation_distance", "must be above contact_distance");
  z.recovery_frames = count(sc, "recovery_frames", 0, 3000);
  const std::string scope = f.word(sc, "recovery_scope");
  if (scope != "hand" && scope != "fighter") f.fail(sc, "recovery_scope", "must be hand or fighter, got '" + scope + "'");
  z.recovery_per_fighter = scope == "fighter";
  z.recovery_power = positive(sc, "recovery_power");
  z.recovery_torque = f.number(sc, "recovery_torque");
  if (!(z.recovery_torque > 0 && z.recovery_torque <= 1)) f.fail(sc, "recovery_torque", "must be in (0, 1]");

  const KvSection& ah = f.section("arm_hit");
  ArmHitParams& arm = m.arm_hit;
  arm.speed_min = positive(ah, "hit_speed_min");
  arm.torque_factor = f.number(ah, "torque_factor");
  if (!(arm.torque_factor >= 0 && arm.torque_factor <= 1)) f.fail(ah, "torque_factor", "must be in [0, 1]");
  arm.frames = count(ah, "weak_frames", 0, 3000);
  arm.block_speed_min = f.number(ah, "block_speed_min");
  if (!(arm.block_speed_min >= 0)) f.fail(ah, "block_speed_min", "must be >= 0 (0 turns blocking off)");

  const KvSection& pl = f.section("planner");
  PlannerParams& q = m.planner;
  q.punch_speed = positive(pl, "punch_speed");
  q.punch_power_min = positive(pl, "punch_power_min");
  q.punch_power_max = positive(pl, "punch_power_max");
  if (q.punch_power_max < q.punch_power_min) f.fail(pl, "punch_power_max", "must be >= punch_power_min");
  q.sigma_time = positive(pl, "sigma_time");
  q.min_interval = positive(pl, "min_interval");
  q.max_interval = positive(pl, "max_interval");
  if (q.max_interval <= q.min_interval) f.fail(pl, "max_interval", "must be above min_interval");
  q.cmaes_sigma_punch = positive(pl, "cmaes_sigma_punch");
  q.cmaes_sigma_null = positive(pl, "cmaes_sigma_null");
  q.cmaes_rate_scale = positive(pl, "cmaes_rate_scale");
  q.hand_relax_sigma_scale = positive(pl, "hand_relax_sigma_scale");
  q.sigma_path = positive(pl, "sigma_path_cm") / 100;
  q.path_lookahead = positive(pl, "path_lookahead_cm") / 100;
  const std::string cov = f.word(pl, "cmaes_covariance");
  if (cov != "full" && cov != "diagonal") f.fail(pl, "cmaes_covariance", "must be full or diagonal, got '" + cov + "'");
  q.cmaes_diagonal = cov == "diagonal";
  q.explode_frames = count(pl, "explode_frames", 1, 100);
  for (const auto& s : f.sections()) {
    if (s.type != "rollouts") continue;
    if (s.name.empty()) f.fail(s, "", "a [rollouts] section needs a name: [rollouts NAME]");
    for (const RolloutConfig& c : m.rollout_configs)
      if (c.name == s.name) f.fail(s, "", "[rollouts " + s.name + "] is given twice");
    RolloutConfig c;
    c.name = s.name;
    c.substeps = count(s, "substeps", 1, 64);
    c.solver_iterations = count(s, "solver_iterations", 1, 200);
    const std::string opp = f.word(s, "opponent");
    if (opp != "track" && opp != "simulate") f.fail(s, "opponent", "must be track or simulate, got '" + opp + "'");
    c.opponent_track = opp == "track";
    const std::string pairs = f.word(s, "collisions");
    if (pairs != "all" && pairs != "needed") f.fail(s, "collisions", "must be all or needed, got '" + pairs + "'");
    if (pairs == "needed" && !c.opponent_track)
      f.fail(s, "collisions", "needed works with opponent = track only (the pairs are those against the track)");
    c.needed_pairs = pairs == "needed";
    c.population = count(s, "population", a.n_last_best + a.n_default_pose + 2, a.n_population);
    c.horizon = positive(s, "horizon_s");
    if (c.horizon > a.tau_horizon + 1e-9) f.fail(s, "horizon_s", "must be at most tau_horizon_s (the plan's span)");
    if (c.horizon < 2 * a.dt - 1e-9) f.fail(s, "horizon_s", "must cover at least 2 frames");
    c.sigma_move = positive(s, "cmaes_sigma_move");
    m.rollout_configs.push_back(c);
  }
  if (m.rollout_configs.empty()) f.fail(pl, "rollouts", "params.kv needs at least one [rollouts NAME] section");
  const std::string chosen = f.word(pl, "rollouts");
  try {
    m = m.withRollouts(chosen);
  } catch (const std::invalid_argument&) {
    f.fail(pl, "rollouts", "no [rollouts " + chosen + "] section");
  }
  const std::string inject = f.word(pl, "inject_shifted_best");
  if (inject != "first" && inject != "every") f.fail(pl, "inject_shifted_best", "must be first or every, got '" + inject + "'");
  q.inject_shifted_best_every = inject == "every";

  for (int level = 1; level <= 3; ++level) {
    const KvSection& s = f.section("ai", "level" + std::to_string(level));
    AiLevel& l = m.ai[static_cast<std::size_t>(level - 1)];
    l.generations = count(s, "generations", 1, 64);
    l.reaction_frames = count(s, "reaction_frames", 0, 300);
    l.punch_interval = count(s, "punch_interval", 1, 3000);
    l.block_chance = f.number(s, "block_chance");
    if (l.block_chance < 0 || l.block_chance > 1) f.fail(s, "block_chance", "must be in [0, 1]");
    l.cover_chance = f.number(s, "cover_chance");
    if (l.cover_chance < 0 || l.cover_chance > 1) f.fail(s, "cover_chance", "must be in [0, 1]");
    l.home_gap = positive(s, "home_gap");
    l.strike_gap = positive(s, "strike_gap");
    if (l.strike_gap > l.home_gap) f.fail(s, "strike_gap", "must be at most home_gap (it steps in to strike)");
    l.counter_wait = count(s, "counter_wait", 0, 3000);
    l.strike_cover = f.number(s, "strike_cover");
    if (l.strike_cover < 0 || l.strike_cover > 1) f.fail(s, "strike_cover", "must be in [0, 1]");
    l.duck_chance = f.number(s, "duck_chance");
    if (l.duck_chance < 0 || l.duck_chance > 1) f.fail(s, "duck_chance", "must be in [0, 1]");
  }
  f.rejectUnused();
}

}  // namespace

int actuatedDof(JointType type) {
  switch (type) {
    case JointType::Ball: return 3;
    case JointType::Hinge: return 1;
    case JointType::Rail: return 0;
  }
  return 0;
}

Eigen::Vector3d Bone::inertia() const {
  // Solid capsule: a cylinder of length L plus a sphere split in two hemispheres, masses
  // by volume; hemispheres offset from the COM by L/2 + 3r/8 (parallel-axis theorem).
  const double L = (capsule_to - capsule_from).norm();
  const double r = radius;
  const double v_cyl = std::numbers::pi * r * r * L;
  const double v_sph = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double m_cyl = mass * v_cyl / (v_cyl + v_sph);
  const double m_sph = mass - m_cyl;
  const double axial = m_cyl * r * r / 2 + m_sph * 2 * r * r / 5;
  const double d = L / 2 + 3 * r / 8;
  const double hemi_own = 83.0 / 320.0 * (m_sph / 2) * r * r;  // each hemisphere about its own COM
  const double transverse = m_cyl * (3 * r * r + L * L) / 12 + 2 * (hemi_own + (m_sph / 2) * d * d);
  Eigen::Vector3d I = Eigen::Vector3d::Constant(transverse);
  I[capsuleAxis()] = axial;
  return I;
}

int Bone::capsuleAxis() const {
  const Eigen::Vector3d seg = capsule_to - capsule_from;
  int longest = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(seg[i]) > std::abs(seg[longest])) longest = i;
  return longest;
}

int Model::boneIndex(const std::string& name) const {
  for (std::size_t i = 0; i < bones.size(); ++i)
    if (bones[i].name == name) return static_cast<int>(i);
  return -1;
}

int Model::jointCoordCount() const {
  int n = 0;
  for (const auto& b : bones) n += b.joint == JointType::Ball ? 4 : b.joint == JointType::Hinge ? 1 : 0;
  return n;
}

std::array<double, kActuatedDof> Model::guardTargets() const {
  std::array<double, kActuatedDof> t{};
  for (const auto& b : bones)
    for (int i = 0; i < actuatedDof(b.joint); ++i)
      t[static_cast<std::size_t>(b.first_dof + i)] = b.guard[static_cast<std::size_t>(i)];
  return t;
}

namespace {

void writeSimulation(const Model& m, ByteWriter& w);
void writeControl(const Model& m, ByteWriter& w);

}  // namespace

std::uint64_t Model::hash() const {
  ByteWriter w;
  writeSimulation(*this, w);
  writeControl(*this, w);
  return hashBytes(w.bytes());
}

std::uint64_t Model::simulationHash() const {
  ByteWriter w;
  writeSimulation(*this, w);
  return hashBytes(w.bytes());
}

namespace {

void writeSimulation(const Model& m, ByteWriter& w) {
  const auto& bones = m.bones;
  const auto& rail = m.rail;
  const auto& paper = m.paper;
  const auto& physics = m.physics;
  const auto& score = m.score;
  auto v3 = [&](const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) w.f64(v[i]);
  };
  w.u32(static_cast<std::uint32_t>(bones.size()));
  for (const auto& b : bones) {
    w.str(b.name);
    w.i32(b.parent);
    w.u8(static_cast<std::uint8_t>(b.joint));
    v3(b.pivot);
    v3(b.axis);
    v3(b.capsule_from);
    v3(b.capsule_to);
    w.f64(b.radius);
    w.f64(b.mass);
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      w.f64(b.lower[k]);
      w.f64(b.upper[k]);
      w.f64(b.guard[k]);
      w.f64(b.kp[k]);
      w.f64(b.kd[k]);
      w.f64(b.torque_max[k]);
    }
  }
  for (double v : {rail.lower, rail.upper, rail.speed_max, rail.gain, rail.force_max, rail.limit_stiffness, rail.limit_damping})
    w.f64(v);
  for (double v : {m.crouch.lower, m.crouch.upper, m.crouch.speed_max, m.crouch.accel_max}) w.f64(v);
  w.f64(paper.dt);
  w.i32(physics.substeps);
  w.i32(physics.solver_iterations);
  for (double v : {physics.gravity, physics.start_distance, physics.joint_limit_stiffness, physics.joint_limit_damping,
                   physics.max_joint_speed, physics.friction})
    w.f64(v);
  for (double v : {score.hit_speed_min, score.hit_speed_full, score.contact_distance, score.separation_distance}) w.f64(v);
  for (int v : {score.points_min, score.points_max, score.points_to_win, score.recovery_frames}) w.i32(v);
  w.u8(score.recovery_per_fighter ? 1 : 0);
  w.f64(score.recovery_power);
  w.f64(score.recovery_torque);
  w.f64(m.arm_hit.speed_min);
  w.f64(m.arm_hit.torque_factor);
  w.i32(m.arm_hit.frames);
  w.f64(m.arm_hit.block_speed_min);
}

void writeControl(const Model& m, ByteWriter& w) {
  const auto& paper = m.paper;
  const auto& planner = m.planner;
  for (double v : {paper.tau_max_task, paper.tau_horizon, paper.tau_opponent_horizon, paper.sigma_pose, paper.sigma_move,
                   paper.sigma_hand_velocity, paper.sigma_hand_relax})
    w.f64(v);
  for (int v : {paper.n_cmaes_updates, paper.n_population, paper.n_last_best, paper.n_default_pose, paper.n_spline_points})
    w.i32(v);
  for (double v :
       {planner.punch_speed, planner.punch_power_min, planner.punch_power_max, planner.sigma_time, planner.min_interval,
        planner.max_interval, planner.cmaes_sigma_punch, planner.cmaes_sigma_move, planner.cmaes_sigma_null,
        planner.cmaes_rate_scale, planner.hand_relax_sigma_scale, planner.sigma_path, planner.path_lookahead})
    w.f64(v);
  w.u8(planner.cmaes_diagonal ? 1 : 0);
  w.i32(planner.explode_frames);
  w.i32(planner.rollout_substeps);
  w.i32(planner.rollout_solver_iterations);
  w.u8(planner.rollout_opponent_track ? 1 : 0);
  w.u8(planner.rollout_needed_pairs ? 1 : 0);
  w.i32(planner.rollout_population);
  w.f64(planner.rollout_horizon);
  w.u8(planner.inject_shifted_best_every ? 1 : 0);
  for (const AiLevel& l : m.ai) {
    w.i32(l.generations);
    w.i32(l.reaction_frames);
    w.i32(l.punch_interval);
    w.f64(l.block_chance);
    w.f64(l.cover_chance);
    w.f64(l.home_gap);
    w.f64(l.strike_gap);
    w.i32(l.counter_wait);
    w.f64(l.strike_cover);
    w.f64(l.duck_chance);
  }
}

}  // namespace

Model Model::withRollouts(const std::string& name) const {
  for (const RolloutConfig& c : rollout_configs) {
    if (c.name != name) continue;
    Model m = *this;
    m.planner.rollouts = c.name;
    m.planner.rollout_substeps = c.substeps;
    m.planner.rollout_solver_iterations = c.solver_iterations;
    m.planner.rollout_opponent_track = c.opponent_track;
    m.planner.rollout_needed_pairs = c.needed_pairs;
    m.planner.rollout_population = c.population;
    m.planner.rollout_horizon = c.horizon;
    m.planner.cmaes_sigma_move = c.sigma_move;
    return m;
  }
  throw std::invalid_argument("no [rollouts " + name + "] configuration");
}

Model loadModel(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw DataError(dir.string(), 0, "", "is not a data folder (no such directory)");
  Model m;
  m.data_dir = dir;
  loadCharacter(m, dir / "character.kv");
  loadParams(m, dir / "params.kv");
  return m;
}

}  // namespace kumite
