#include "kumite/control/costs.h"

#include <algorithm>
#include <cmath>

#include "kumite/control/punch_path.h"

namespace kumite {

CostModel::CostModel(const Model& model) : lifecycle(model) {
  World w(model);
  w.load(initialState(model));
  const Eigen::Quaterniond frame_rot(w.fighterFrame(0).linear());
  for (std::size_t b = 0; b < model.bones.size(); ++b)
    guard_rotation.push_back(frame_rot.conjugate() * w.bonePose(0, static_cast<int>(b)).orientation);
  for (int h = 0; h < 2; ++h) guard_hand[static_cast<std::size_t>(h)] = w.fighterFrame(0).inverse() * w.handPosition(0, h);
  // An arm is a hand and its ancestors below the torso.
  arm_side.assign(model.bones.size(), -1);
  for (int h = 0; h < 2; ++h)
    for (int b = model.hand[static_cast<std::size_t>(h)]; b > 0 && b != model.torso;
         b = model.bones[static_cast<std::size_t>(b)].parent)
      arm_side[static_cast<std::size_t>(b)] = h;
}

Eigen::Vector3d punchPoint(const World& world, int f, HitTarget target) {
  const Model& m = world.model();
  if (target == HitTarget::Head) return world.boneCenter(f, m.head);
  const Capsule chest = world.boneCapsule(f, m.torso);
  return chest.a.z() > chest.b.z() ? chest.a : chest.b;
}

Eigen::Vector3d punchAim(const World& world, int f, const Task& task, const Eigen::Vector3d& fist, double lookahead) {
  if (task.path.curved()) {
    const WorldPath path = worldPath(world, f, task.path);
    const PathNearest near = nearestOnPath(path, fist);
    if (near.along + lookahead < near.length) return pointAlong(path, near.along + lookahead);
  }
  return punchPoint(world, 1 - f, task.target);
}

double punchPower(const Model& model, double speed) {
  const ScoreParams& s = model.score;
  const double t = std::clamp((speed - s.hit_speed_min) / (s.hit_speed_full - s.hit_speed_min), 0.0, 1.0);
  return model.planner.punch_power_min + (model.planner.punch_power_max - model.planner.punch_power_min) * t;
}

StateCost stateCost(const CostModel& costs, const World& world, int f, const FighterTasks& tasks, const FrameEvents& events,
                    RolloutMemory& memory) {
  const Model& m = world.model();
  const PaperParams& p = m.paper;
  StateCost c;
  const Eigen::Isometry3d frame_tf = world.fighterFrame(f);
  const Eigen::Quaterniond frame_rot(frame_tf.linear());
  // The paper sums the pose cost over every bone. We leave out the bones of an arm whose hand
  // has a task: a punch swings the shoulder 90° or more, a pose cost of about 20 per bone
  // and frame that buries the punch's velocity term (at most (v/σ_HandVelocity)² ≈ 8) and
  // kept the optimizer in the guard (measured: 2 of 6 punches landed; see tests/control).
  std::array<bool, 2> arm_busy{};
  for (int h = 0; h < 2; ++h) arm_busy[static_cast<std::size_t>(h)] = tasks[static_cast<std::size_t>(h)].kind != TaskKind::Null;
  for (std::size_t b = 1; b < m.bones.size(); ++b) {  // bone 0 (the pelvis) never rotates
    const int side = costs.arm_side[b];
    if (side >= 0 && arm_busy[static_cast<std::size_t>(side)]) continue;
    const Eigen::Quaterniond q = frame_rot.conjugate() * world.bonePose(f, static_cast<int>(b)).orientation;
    const double angle = q.angularDistance(costs.guard_rotation[b]);
    c.pose += (angle / p.sigma_pose) * (angle / p.sigma_pose);
  }
  for (int h = 0; h < 2; ++h) {
    const Task& task = tasks[static_cast<std::size_t>(h)];
    if (task.kind == TaskKind::Null) continue;
    const Eigen::Vector3d hand = world.handPosition(f, h);
    if (task.kind == TaskKind::Move) {
      const double d = (hand - task.position).norm() / p.sigma_move;
      c.move += d * d;
      continue;
    }
    // A curved punch's hit is "the punch happened" only once its fist has come along the path
    // to its last 2 x path_lookahead (as of the frame before: the strike at the path's end);
    // a hit that cuts the path short earns no PunchPower (data/params.kv, "Curved punches").
    const auto uh = static_cast<std::size_t>(h);
    bool along_path = true;
    if (task.path.curved()) {
      const PathNearest near = nearestOnPath(worldPath(world, f, task.path), hand);
      const bool on_path = near.distance <= 3 * m.planner.sigma_path;
      // The first frame of a rollout starts from where the fist is (the frame before is the
      // state planned from); after that the fist advances only while it stays within
      // 3 sigma_path of the path.
      if (memory.path_along[uh] < 0) memory.path_along[uh] = on_path ? near.along : 0.0;
      along_path = memory.path_along[uh] >= near.length - 2 * m.planner.path_lookahead;
      if (on_path) memory.path_along[uh] = std::max(memory.path_along[uh], near.along);
    }
    bool now = false;
    for (const Hit& hit : events.hits)
      if (hit.fighter == f && hit.hand == h && hit.target == task.target && !memory.punched[static_cast<std::size_t>(h)] &&
          along_path) {
        c.punch -= punchPower(m, hit.speed);
        now = true;
      }
    if (now) {
      memory.punched[static_cast<std::size_t>(h)] = true;
    } else if (memory.punched[static_cast<std::size_t>(h)]) {
      // The guard moves with the pelvis, along the rail and down with a crouch.
      const Eigen::Vector3d relax = frame_tf * (costs.guard_hand[static_cast<std::size_t>(h)] + world.pelvisOffset(f));
      const double d = (hand - relax).norm() / (p.sigma_hand_relax * m.planner.hand_relax_sigma_scale);
      c.punch += d * d;
    } else {
      // A curved punch heads for its path's point path_lookahead beyond the fist's nearest
      // one, and pays for the fist's distance from the path; past the path's end it aims at
      // the target as a straight punch does (data/params.kv, "Curved punches").
      if (task.path.curved()) {
        const double e_path = nearestOnPath(worldPath(world, f, task.path), hand).distance / m.planner.sigma_path;
        c.path += e_path * e_path;
      }
      const Eigen::Vector3d to = punchAim(world, f, task, hand, m.planner.path_lookahead) - hand;
      const Eigen::Vector3d v_des =
          to.norm() > 1e-9 ? Eigen::Vector3d(to.normalized() * m.planner.punch_speed) : Eigen::Vector3d::Zero();
      const double e = (world.boneVelocity(f, m.hand[static_cast<std::size_t>(h)]).linear - v_des).norm() / p.sigma_hand_velocity;
      c.punch += e * e;
    }
  }
  return c;
}

}  // namespace kumite
