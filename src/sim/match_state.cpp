// MatchState bytes, hash, initial state and difference reports.

#include "kumite/sim/match_state.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kumite/sim/bytes.h"
#include "kumite/sim/hash.h"
#include "kumite/sim/state_validation.h"

namespace kumite {
namespace {

constexpr std::uint32_t kMagic = 0x54534d4b;  // "KMST" little-endian

Action readCheckedAction(ByteReader& r) {
  const Action a = readAction(r);
  if (a.rail < -Action::kRailScale || a.rail > Action::kRailScale) r.fail("rail command out of range");
  if (a.crouch < -Action::kCrouchScale || a.crouch > Action::kCrouchScale) r.fail("crouch command out of range");
  return a;
}

}  // namespace

const char* resultName(MatchResult r) {
  switch (r) {
    case MatchResult::Running: return "running";
    case MatchResult::FirstWins: return "first_wins";
    case MatchResult::SecondWins: return "second_wins";
    case MatchResult::Draw: return "draw";
  }
  return "?";
}

std::vector<std::uint8_t> MatchState::toBytes(const Model& model) const {
  ByteWriter w;
  w.u32(kMagic);
  w.u16(kVersion);
  w.u64(model.simulationHash());
  w.u32(frame);
  w.f64(start_distance);
  w.u8(static_cast<std::uint8_t>(result));
  for (const auto& f : fighters) {
    w.f64(f.rail_pos);
    w.f64(f.rail_vel);
    w.f64(f.crouch_pos);
    w.f64(f.crouch_vel);
    w.u16(static_cast<std::uint16_t>(f.joint_pos.size()));
    for (double v : f.joint_pos) w.f64(v);
    w.u16(static_cast<std::uint16_t>(f.joint_vel.size()));
    for (double v : f.joint_vel) w.f64(v);
    writeAction(w, f.action);
    for (const auto& h : f.hands) {
      w.u8(h.touching ? 1 : 0);
      w.i32(h.last_hit_frame);
      w.u8(h.last_hit_points);
      w.u8(static_cast<std::uint8_t>(h.last_hit_target));
      w.i32(h.last_blocked_frame);
    }
    w.i32(f.score);
    w.u16(f.hits);
    for (std::int32_t u : f.arm_weak_until) w.i32(u);
  }
  return w.take();
}

MatchState MatchState::fromBytes(std::span<const std::uint8_t> bytes, const Model& model) {
  ByteReader r(bytes, "match state");
  if (r.u32() != kMagic) r.fail("not a match state (bad magic)");
  const auto version = r.u16();
  if (version != kVersion)
    r.fail("state version " + std::to_string(version) + ", this build reads " + std::to_string(kVersion) +
           (version < kVersion ? " (written by an older build of Kumite)" : " (written by a newer build of Kumite)"));
  if (r.u64() != model.simulationHash()) r.fail("written for a different character model or parameters (model hash mismatch)");
  MatchState s;
  s.frame = r.u32();
  s.start_distance = r.f64();
  if (!(s.start_distance > 0 && s.start_distance < 100)) r.fail("start distance out of range");
  const auto result = r.u8();
  if (result > static_cast<std::uint8_t>(MatchResult::Draw)) r.fail("unknown match result " + std::to_string(result));
  s.result = static_cast<MatchResult>(result);
  const auto coords = static_cast<std::size_t>(model.jointCoordCount());
  for (auto& f : s.fighters) {
    f.rail_pos = r.f64();
    f.rail_vel = r.f64();
    f.crouch_pos = r.f64();
    f.crouch_vel = r.f64();
    if (r.u16() != coords) r.fail("joint position count does not match the model");
    f.joint_pos.resize(coords);
    for (auto& v : f.joint_pos) v = r.f64();
    if (r.u16() != kActuatedDof) r.fail("joint velocity count does not match the model");
    f.joint_vel.resize(kActuatedDof);
    for (auto& v : f.joint_vel) v = r.f64();
    // Ball joints hold unit quaternions; anything else is corruption.
    std::size_t k = 0;
    for (const auto& b : model.bones) {
      if (b.joint == JointType::Ball) {
        const double n = std::sqrt(f.joint_pos[k] * f.joint_pos[k] + f.joint_pos[k + 1] * f.joint_pos[k + 1] +
                                   f.joint_pos[k + 2] * f.joint_pos[k + 2] + f.joint_pos[k + 3] * f.joint_pos[k + 3]);
        if (std::abs(n - 1.0) > 1e-6) r.fail("joint '" + b.name + "' holds a non-unit quaternion");
        k += 4;
      } else if (b.joint == JointType::Hinge) {
        k += 1;
      }
    }
    f.action = readCheckedAction(r);
    for (auto& h : f.hands) {
      const auto touching = r.u8();
      if (touching > 1) r.fail("bad touching flag");
      h.touching = touching == 1;
      h.last_hit_frame = r.i32();
      h.last_hit_points = r.u8();
      const auto target = r.u8();
      if (target > static_cast<std::uint8_t>(HitTarget::Chest)) r.fail("unknown hit target " + std::to_string(target));
      h.last_hit_target = static_cast<HitTarget>(target);
      h.last_blocked_frame = r.i32();
    }
    f.score = r.i32();
    if (f.score < 0) r.fail("negative score");
    f.hits = r.u16();
    for (auto& u : f.arm_weak_until) u = r.i32();
  }
  r.expectEnd();
  validateState(s, model, "match state");  // every field's range (state_validation.h)
  return s;
}

int MatchState::versionOf(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 6) return -1;
  const std::uint32_t magic = bytes[0] | bytes[1] << 8 | bytes[2] << 16 | static_cast<std::uint32_t>(bytes[3]) << 24;
  if (magic != kMagic) return -1;
  return bytes[4] | bytes[5] << 8;
}

std::uint64_t MatchState::hash(const Model& model) const { return hashBytes(toBytes(model)); }

void setFighterPose(const Model& model, FighterState& f, const std::array<double, kActuatedDof>& targets) {
  f.action = Action::fromTargets(targets, 0.0);
  f.joint_pos.clear();
  for (const auto& b : model.bones) {
    if (b.joint == JointType::Ball) {
      // Exactly the quantized target, so a held pose starts with zero error.
      Eigen::Vector3d rv;
      for (int i = 0; i < 3; ++i) rv[i] = f.action.targetRadians(b.first_dof + i);
      const double angle = rv.norm();
      const Eigen::Quaterniond q =
          angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, rv / angle)) : Eigen::Quaterniond::Identity();
      for (double v : {q.x(), q.y(), q.z(), q.w()}) f.joint_pos.push_back(v);
    } else if (b.joint == JointType::Hinge) {
      f.joint_pos.push_back(f.action.targetRadians(b.first_dof));
    }
  }
  f.joint_vel.assign(kActuatedDof, 0.0);
}

MatchState initialState(const Model& model, double distance) {
  MatchState s;
  s.start_distance = distance > 0 ? distance : model.physics.start_distance;
  for (auto& f : s.fighters) setFighterPose(model, f, model.guardTargets());
  return s;
}

// describeDifferences is in state_diff.cpp, with the other field-by-field reports.

}  // namespace kumite
