// Range checks of decoded states, field by field through the one field table.

#include "kumite/sim/state_validation.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "kumite/sim/errors.h"
#include "kumite/sim/state_fields.h"

namespace kumite {
namespace {

std::string number(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

void validateState(const MatchState& s, const Model& model, const std::string& what) {
  const std::vector<StateField> fields = stateFields(s, model);
  auto fail = [&](const StateField& f, const std::string& range) {
    throw DecodeError(what + ": " + f.key + " = " + number(f.value) + " is out of range (" + range + ")");
  };
  auto within = [&](const StateField& f, double lo, double hi, const std::string& unit) {
    if (!(f.value >= lo && f.value <= hi)) fail(f, number(lo) + " to " + number(hi) + (unit.empty() ? "" : " " + unit));
  };
  auto boneOf = [&](const StateField& f) -> const Bone* {
    const int i = model.boneIndex(f.part);
    return i < 0 ? nullptr : &model.bones[static_cast<std::size_t>(i)];
  };
  const double pi = std::numbers::pi;
  const double substeps = std::max(1, model.physics.substeps);
  const double hit_max = 2.0 * substeps * model.score.points_max;
  for (const StateField& f : fields) {
    if (!std::isfinite(f.value)) fail(f, "not a finite number");
    const std::string& q = f.quantity;
    if (f.fighter < 0) {
      if (f.key == "frame")
        within(f, 0, 1e9, "");
      else if (f.key == "start_distance") {
        if (!(f.value > 0 && f.value <= 20)) fail(f, "above 0, at most 20 m");
      }
      continue;
    }
    const Bone* bone = boneOf(f);
    if (f.part == "rail") {
      if (q == "position")
        within(f, model.rail.lower - 1, model.rail.upper + 1, "m");
      else if (q == "velocity")
        within(f, -20 * model.rail.speed_max, 20 * model.rail.speed_max, "m/s");
      else if (q == "command")
        within(f, -Action::kRailScale, Action::kRailScale, "");
    } else if (f.part == "crouch") {
      // The crouch rule keeps both exactly within the limits (crouch.h).
      if (q == "position")
        within(f, model.crouch.lower, model.crouch.upper, "m");
      else if (q == "velocity")
        within(f, -model.crouch.speed_max, model.crouch.speed_max, "m/s");
      else if (q == "command")
        within(f, -Action::kCrouchScale, Action::kCrouchScale, "");
    } else if (q.rfind("target", 0) == 0) {
      // An action's joint targets may be any int16, as on the wire: the planner's samples reach
      // past the joint limits (quantized to the int16 ends) and the drives clamp them.
      continue;
    } else if (q.rfind("quaternion", 0) == 0) {
      within(f, -1 - 1e-6, 1 + 1e-6, "");
    } else if (q == "angle" && bone) {
      within(f, bone->lower[0] - pi, bone->upper[0] + pi, "rad");
    } else if (q.rfind("angular velocity", 0) == 0) {
      within(f, -2 * model.physics.max_joint_speed, 2 * model.physics.max_joint_speed, "rad/s");
    } else if (q == "last hit frame") {
      within(f, -1, static_cast<double>(s.frame), "");
    } else if (q == "last hit points") {
      within(f, 0, model.score.points_max, "");
    } else if (q == "score") {
      within(f, 0, model.score.points_to_win + hit_max, "points");
    } else if (q == "hits") {
      within(f, 0, hit_max * (static_cast<double>(s.frame) + 1), "");
    } else if (q == "weak until frame") {
      // Set during a frame to at most that frame + 1 + weak_frames (arm_hits.h).
      within(f, 0, static_cast<double>(s.frame) + model.arm_hit.frames, "");
    }
  }
  // Unit quaternions: the components were checked one by one above, the norm here.
  for (std::size_t i = 0; i + 3 < fields.size(); ++i) {
    if (fields[i].quantity != "quaternion x") continue;
    double n = 0;
    for (std::size_t k = 0; k < 4; ++k) n += fields[i + k].value * fields[i + k].value;
    if (std::abs(std::sqrt(n) - 1.0) > 1e-6)
      throw DecodeError(what + ": joint '" + fields[i].part + "' of fighter " + std::to_string(fields[i].fighter) +
                        " holds a non-unit quaternion (norm " + number(std::sqrt(n)) + ")");
  }
}

}  // namespace kumite
