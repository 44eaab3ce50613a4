// The arm-hit rule: a hard hit of a hand on an upper arm or forearm weakens that arm's
// torque limits for [arm_hit] weak_frames frames, then they come back; a soft hit does
// nothing; arm hits never score.

#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/sim/arm_hits.h"
#include "kumite/sim/world.h"
#include "strike.h"

using namespace kumite;

namespace {

int bone(const Model& m, const char* name) { return m.boneIndex(name); }

// From the guard at frame 10, fighter 1's left arm weakened until `until`, both fighters
// swing the left shoulder forward as hard as it goes for `frames` frames. Returns the state after.
MatchState swingLeftShoulder(const Model& m, std::int32_t until, int frames) {
  MatchState s = initialState(m);
  s.frame = 10;
  s.fighters[1].arm_weak_until[0] = until;
  World w(m);
  w.load(s);
  auto targets = m.guardTargets();
  const Bone& sh = m.bones[static_cast<std::size_t>(bone(m, "upper_arm_l"))];
  targets[static_cast<std::size_t>(sh.first_dof + 1)] = sh.lower[1];  // raise the arm forward, far past where it is
  const Action a = Action::fromTargets(targets, 0.0);
  for (int i = 0; i < frames; ++i) w.step(a, a);
  return w.save();
}

}  // namespace

TEST_CASE("arm hits: only upper arms and forearms take them, each belongs to its side", "[arm_hit]") {
  const Model& m = test::builtinModel();
  CHECK(armOf(m, bone(m, "upper_arm_l")) == 0);
  CHECK(armOf(m, bone(m, "forearm_l")) == 0);
  CHECK(armOf(m, bone(m, "hand_l")) == 0);
  CHECK(armOf(m, bone(m, "forearm_r")) == 1);
  CHECK(armOf(m, m.torso) == -1);
  CHECK(armOf(m, m.head) == -1);
  CHECK(armOf(m, m.pelvis) == -1);
  CHECK(takesArmHits(m, bone(m, "upper_arm_r")));
  CHECK(takesArmHits(m, bone(m, "forearm_l")));
  CHECK_FALSE(takesArmHits(m, m.hand[0]));
  CHECK_FALSE(takesArmHits(m, m.torso));
}

TEST_CASE("arm hits: a hard hit weakens the arm for weak_frames frames, a new hit never shortens it", "[arm_hit]") {
  const Model& m = test::builtinModel();
  const ArmHitParams& r = m.arm_hit;
  REQUIRE(r.frames > 0);
  REQUIRE(r.torque_factor < 1);
  CHECK_FALSE(hardArmHit(r, r.speed_min * 0.99));
  CHECK(hardArmHit(r, r.speed_min));
  ArmHitParams off = r;
  off.frames = 0;
  CHECK_FALSE(hardArmHit(off, 100.0));

  FighterState f = initialState(m).fighters[0];
  const int forearm = bone(m, "forearm_r");
  CHECK(torqueScale(m, f, forearm, 0) == 1.0);
  weakenArm(r, f, 1, 10);  // hit during frame 10
  CHECK(f.arm_weak_until[0] == 0);
  CHECK(f.arm_weak_until[1] == 11 + r.frames);
  CHECK(armWeak(f, 1, 10));  // the rest of the frame of the hit
  CHECK(armWeakFramesLeft(f, 1, 11) == r.frames);
  CHECK(torqueScale(m, f, forearm, 11) == r.torque_factor);
  CHECK(torqueScale(m, f, bone(m, "upper_arm_r"), 11) == r.torque_factor);
  CHECK(torqueScale(m, f, m.hand[1], 11) == r.torque_factor);
  CHECK(torqueScale(m, f, bone(m, "forearm_l"), 11) == 1.0);  // the other arm keeps its strength
  CHECK(torqueScale(m, f, m.torso, 11) == 1.0);
  CHECK(armWeak(f, 1, static_cast<std::uint32_t>(10 + r.frames)));
  CHECK_FALSE(armWeak(f, 1, static_cast<std::uint32_t>(11 + r.frames)));  // recovered
  CHECK(torqueScale(m, f, forearm, static_cast<std::uint32_t>(11 + r.frames)) == 1.0);
  CHECK(armWeakFramesLeft(f, 1, static_cast<std::uint32_t>(11 + r.frames)) == 0);
  weakenArm(r, f, 1, 20);
  CHECK(f.arm_weak_until[1] == 21 + r.frames);
  weakenArm(r, f, 1, 15);  // an earlier frame (never happens in a match) keeps the later end
  CHECK(f.arm_weak_until[1] == 21 + r.frames);
}

TEST_CASE("arm hits: a weakened arm's muscles give less torque, and stepping is unchanged once it recovered", "[arm_hit]") {
  const Model& m = test::builtinModel();
  const Bone& sh = m.bones[static_cast<std::size_t>(bone(m, "upper_arm_l"))];
  const auto d = static_cast<std::size_t>(sh.first_dof + 1);
  const MatchState strong = swingLeftShoulder(m, 0, 1);
  const MatchState weak = swingLeftShoulder(m, 1000, 1);
  const double v_strong = std::abs(strong.fighters[1].joint_vel[d]);
  const double v_weak = std::abs(weak.fighters[1].joint_vel[d]);
  INFO("left shoulder speed after a frame at its torque limit: full " << v_strong << " rad/s, weakened " << v_weak);
  CHECK(v_weak < 0.6 * v_strong);
  // Fighter 0's arms were never weak: its swing is fighter 1's at full strength.
  CHECK(std::abs(weak.fighters[0].joint_vel[d]) == Approx(v_strong).epsilon(1e-6));

  // Weak until frame 10, the state's own frame: recovered, bit for bit the never-weakened swing.
  const MatchState recovered = swingLeftShoulder(m, 10, 3);
  const MatchState never = swingLeftShoulder(m, 0, 3);
  CHECK(recovered.fighters[1].joint_pos == never.fighters[1].joint_pos);
  CHECK(recovered.fighters[1].joint_vel == never.fighters[1].joint_vel);

  // Weak until frame 11: the first frame weak (as weak throughout), then full strength again.
  CHECK(swingLeftShoulder(m, 11, 1).fighters[1].joint_vel == weak.fighters[1].joint_vel);
  const MatchState partly = swingLeftShoulder(m, 11, 2);
  CHECK(partly.fighters[1].joint_vel != swingLeftShoulder(m, 1000, 2).fighters[1].joint_vel);
  CHECK(partly.fighters[1].joint_vel != swingLeftShoulder(m, 0, 2).fighters[1].joint_vel);
}

TEST_CASE("arm hits: a hard hand hit on a forearm weakens that arm in the World and scores nothing", "[arm_hit]") {
  const Model& m = test::builtinModel();
  // Fighter 0's right hand at 5 m/s (closing at 4.8 m/s) towards fighter 1's left forearm
  // (the one straight ahead of it), fighter 1 in its guard.
  const int forearm = bone(m, "forearm_l");
  World w(m);
  w.load(test::strikeBoneState(m, forearm, 5.0, 0.03, m.guardTargets()));
  const auto hits = test::holdAndStep(w, 6);
  CHECK(hits.empty());
  MatchState s = w.save();
  CHECK(s.fighters[0].score == 0);
  CHECK(s.fighters[1].score == 0);
  CHECK(s.fighters[0].arm_weak_until == std::array<std::int32_t, 2>{0, 0});
  CHECK(s.fighters[1].arm_weak_until[1] == 0);
  const std::int32_t until = s.fighters[1].arm_weak_until[0];
  REQUIRE(until > static_cast<std::int32_t>(s.frame));
  CHECK(until <= static_cast<std::int32_t>(s.frame) + m.arm_hit.frames);
  CHECK(until >= static_cast<std::int32_t>(s.frame) + m.arm_hit.frames - 6);
  CHECK(torqueScale(m, s.fighters[1], forearm, s.frame) == m.arm_hit.torque_factor);
  // Fighter 0 steps back out of reach; the arm recovers: weak up to frame until - 1, full
  // strength from frame `until` on.
  s.fighters[0].rail_pos = m.rail.lower;
  s.fighters[0].rail_vel = 0;
  setFighterPose(m, s.fighters[0], m.guardTargets());
  w.load(s);
  const Action guard = Action::fromTargets(m.guardTargets(), 0.0);
  while (static_cast<std::int32_t>(w.frame()) < until - 1) w.step(guard, guard);
  CHECK(armWeak(w.save().fighters[1], 0, w.frame()));
  w.step(guard, guard);
  s = w.save();
  CHECK(s.frame == static_cast<std::uint32_t>(until));
  CHECK(s.fighters[1].arm_weak_until[0] == until);
  CHECK_FALSE(armWeak(s.fighters[1], 0, s.frame));
  CHECK(torqueScale(m, s.fighters[1], forearm, s.frame) == 1.0);
  CHECK(s.fighters[0].score + s.fighters[1].score == 0);
}

TEST_CASE("arm hits: a soft touch on a forearm does nothing", "[arm_hit]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(test::strikeBoneState(m, bone(m, "forearm_l"), 1.0, 0.03, m.guardTargets()));
  const auto hits = test::holdAndStep(w, 6);
  CHECK(hits.empty());
  const MatchState s = w.save();
  CHECK(s.fighters[1].arm_weak_until == std::array<std::int32_t, 2>{0, 0});
  CHECK(s.fighters[1].score + s.fighters[0].score == 0);
}

TEST_CASE("recovery: an arm's torque limits start at recovery_torque after its hand's scoring hit and rise back to full",
          "[arm_hit][score]") {
  Model m = test::builtinModel();
  m.score.recovery_frames = 60;
  m.score.recovery_torque = 0.4;
  m.score.recovery_per_fighter = true;
  m.arm_hit.frames = 0;  // the arm-hit rule apart
  FighterState f = initialState(m).fighters[0];
  const int forearm_l = bone(m, "forearm_l"), forearm_r = bone(m, "forearm_r");
  CHECK(recoveryTorqueScale(m.score, f, 0, 100) == 1.0);  // no hit yet
  f.hands[1].last_hit_frame = 100;                        // the right hand scored during frame 100
  CHECK(recoveryTorqueScale(m.score, f, 1, 100) == Approx(0.4));
  CHECK(recoveryTorqueScale(m.score, f, 1, 130) == Approx(0.7));  // half-way
  CHECK(recoveryTorqueScale(m.score, f, 1, 159) == Approx(0.4 + 0.6 * 59.0 / 60));
  CHECK(recoveryTorqueScale(m.score, f, 1, 160) == 1.0);
  CHECK(armRecoveryFramesLeft(m.score, f, 1, 100) == 60);
  CHECK(armRecoveryFramesLeft(m.score, f, 1, 130) == 30);
  CHECK(armRecoveryFramesLeft(m.score, f, 1, 160) == 0);
  // Only the arm whose hand scored, whatever recovery_scope says for the points: the other
  // arm keeps the guard; the trunk never weakens.
  for (const bool per_fighter : {true, false}) {
    m.score.recovery_per_fighter = per_fighter;
    CHECK(torqueScale(m, f, forearm_l, 130) == 1.0);
    CHECK(armRecoveryFramesLeft(m.score, f, 0, 130) == 0);
    CHECK(torqueScale(m, f, forearm_r, 130) == Approx(0.7));
    CHECK(torqueScale(m, f, m.hand[1], 130) == Approx(0.7));
    CHECK(torqueScale(m, f, m.torso, 130) == 1.0);
  }
  // Both rules at once multiply.
  m.arm_hit.frames = 45;
  f.arm_weak_until[1] = 200;
  CHECK(torqueScale(m, f, forearm_r, 130) == Approx(0.7 * m.arm_hit.torque_factor));
  // Off: recovery_torque 1, or no recovery at all.
  m.score.recovery_torque = 1;
  CHECK(recoveryTorqueScale(m.score, f, 1, 101) == 1.0);
  CHECK(armRecoveryFramesLeft(m.score, f, 1, 101) == 0);
  m.score.recovery_torque = 0.4;
  m.score.recovery_frames = 0;
  CHECK(recoveryTorqueScale(m.score, f, 1, 101) == 1.0);
}

TEST_CASE("recovery: an arm whose hand just scored swings slower than a rested one", "[arm_hit][score]") {
  Model m = test::builtinModel();
  m.score.recovery_torque = 0.4;
  const Bone& sh = m.bones[static_cast<std::size_t>(bone(m, "upper_arm_l"))];
  const auto d = static_cast<std::size_t>(sh.first_dof + 1);
  auto swing = [&](std::int32_t last_hit) {
    MatchState s = initialState(m);
    s.frame = 100;
    s.fighters[1].hands[0].last_hit_frame = last_hit;
    World w(m);
    w.load(s);
    auto targets = m.guardTargets();
    targets[d] = sh.lower[1];
    const Action a = Action::fromTargets(targets, 0.0);
    w.step(a, a);
    return std::abs(w.save().fighters[1].joint_vel[d]);
  };
  const double rested = swing(-1), just_hit = swing(99), recovered = swing(100 - m.score.recovery_frames);
  INFO("left shoulder speed after one frame: rested " << rested << ", just scored " << just_hit << " rad/s");
  CHECK(just_hit < 0.7 * rested);
  CHECK(recovered == rested);  // bit for bit once recovered
}

TEST_CASE("blocked punches: a hand striking the opponent's arm at block_speed_min or faster is blocked in the World",
          "[arm_hit][block]") {
  const Model& m = test::builtinModel();
  REQUIRE(m.arm_hit.block_speed_min > 0);
  // Fighter 0's right hand at 5 m/s into fighter 1's left forearm, and into its left hand.
  for (const char* name : {"forearm_l", "hand_l"}) {
    INFO(name);
    World w(m);
    w.load(test::strikeBoneState(m, bone(m, name), 5.0, 0.03, m.guardTargets()));
    const std::uint32_t from = w.frame();
    CHECK(test::holdAndStep(w, 6).empty());
    const MatchState s = w.save();
    const std::int32_t at = s.fighters[0].hands[1].last_blocked_frame;
    CHECK(at >= static_cast<std::int32_t>(from));
    CHECK(at < static_cast<std::int32_t>(s.frame));
    CHECK(s.fighters[0].hands[0].last_blocked_frame == -1);  // the other hand struck nothing
    // The hand that was struck, still in its guard, is not blocked.
    CHECK(s.fighters[1].hands[0].last_blocked_frame == -1);
    CHECK(s.fighters[1].hands[1].last_blocked_frame == -1);
  }
}

TEST_CASE("blocked punches: a slow touch on an arm, or any touch with the rule off, blocks nothing", "[arm_hit][block]") {
  Model off = test::builtinModel();
  off.arm_hit.block_speed_min = 0;
  for (const auto& [model, speed] : {std::pair<const Model*, double>{&test::builtinModel(), 0.5}, {&off, 5.0}}) {
    INFO("block_speed_min " << model->arm_hit.block_speed_min << ", strike at " << speed << " m/s");
    World w(*model);
    w.load(test::strikeBoneState(*model, bone(*model, "forearm_l"), speed, 0.03, model->guardTargets()));
    test::holdAndStep(w, 6);
    const MatchState s = w.save();
    for (const auto& f : s.fighters)
      for (const auto& h : f.hands) CHECK(h.last_blocked_frame == -1);
  }
}
