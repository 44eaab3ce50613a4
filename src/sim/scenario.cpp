#include "kumite/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kumite {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct BoneAngles {
  const char* bone;
  std::array<double, 3> deg;
};

void setBone(const Model& m, std::array<double, kActuatedDof>& t, const BoneAngles& a) {
  const int i = m.boneIndex(a.bone);
  if (i < 0) return;  // a model without this bone keeps its guard there
  const Bone& b = m.bones[static_cast<std::size_t>(i)];
  for (int d = 0; d < actuatedDof(b.joint); ++d) {
    const auto k = static_cast<std::size_t>(d);
    t[static_cast<std::size_t>(b.first_dof + d)] = std::clamp(a.deg[k] * kDeg, b.lower[k], b.upper[k]);
  }
}

// A uniform double in [0, 1) from 53 bits of a hash.

}  // namespace

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::string scenarioName(Scenario s) {
  switch (s) {
    case Scenario::Guard: return "guard";
    case Scenario::Sparring: return "sparring";
    case Scenario::Random: return "random";
  }
  return "?";
}

std::optional<Scenario> parseScenario(const std::string& name) {
  for (Scenario s : {Scenario::Guard, Scenario::Sparring, Scenario::Random})
    if (scenarioName(s) == name) return s;
  return std::nullopt;
}

std::array<double, kActuatedDof> keyPose(const Model& m, KeyPose pose) {
  auto t = m.guardTargets();
  switch (pose) {
    case KeyPose::Guard: break;
    case KeyPose::PunchHeadRight:
      setBone(m, t, {"torso", {0, 12, 25}});
      setBone(m, t, {"upper_arm_r", {20, -100, 0}});
      setBone(m, t, {"forearm_r", {8, 0, 0}});
      break;
    case KeyPose::PunchHeadLeft:
      setBone(m, t, {"torso", {0, 12, -25}});
      setBone(m, t, {"upper_arm_l", {-20, -100, 0}});
      setBone(m, t, {"forearm_l", {8, 0, 0}});
      break;
    case KeyPose::PunchChestRight:
      setBone(m, t, {"torso", {0, 15, 25}});
      setBone(m, t, {"upper_arm_r", {15, -80, 0}});
      setBone(m, t, {"forearm_r", {10, 0, 0}});
      break;
    case KeyPose::PunchChestLeft:
      setBone(m, t, {"torso", {0, 15, -25}});
      setBone(m, t, {"upper_arm_l", {-15, -80, 0}});
      setBone(m, t, {"forearm_l", {10, 0, 0}});
      break;
    case KeyPose::Block:
      setBone(m, t, {"upper_arm_l", {-35, -75, 30}});
      setBone(m, t, {"forearm_l", {95, 0, 0}});
      setBone(m, t, {"upper_arm_r", {35, -75, -30}});
      setBone(m, t, {"forearm_r", {95, 0, 0}});
      break;
  }
  return t;
}

namespace {

// The sparring script: a 60-frame cycle, fighter 1 running 25 frames behind fighter 0.
Action sparring(const Model& m, int fighter, std::uint32_t frame) {
  const std::uint32_t t = (frame + (fighter == 1 ? 35u : 0u)) % 60u;
  struct Beat {
    std::uint32_t until;
    KeyPose pose;
    double rail;
    double crouch;  // down from frame 18 to 36 of the cycle, up again from 36
  };
  static constexpr Beat kBeats[] = {
      {10, KeyPose::Guard, 1.0, 0.0},           {18, KeyPose::PunchHeadRight, 0.5, 0.0}, {28, KeyPose::Guard, 0.0, -1.0},
      {36, KeyPose::PunchChestLeft, 0.5, -0.5}, {46, KeyPose::Block, -0.3, 1.0},         {52, KeyPose::PunchHeadLeft, 0.2, 1.0},
      {60, KeyPose::Guard, -0.8, 0.0},
  };
  for (const Beat& b : kBeats)
    if (t < b.until) return Action::fromTargets(keyPose(m, b.pose), {b.rail, b.crouch});
  return Action::guard(m);
}

// Random: a new pose every 8 frames, from (seed, fighter, segment) alone.
Action random(const Model& m, std::uint64_t seed, int fighter, std::uint32_t frame) {
  const std::uint64_t segment = frame / 8;
  std::uint64_t h = mix64(seed ^ mix64(static_cast<std::uint64_t>(fighter) * 0x100000001b3ull + segment));
  const double pick = unitOfHash(h);
  std::array<double, kActuatedDof> t;
  if (pick < 0.45) {
    static constexpr KeyPose kPoses[] = {KeyPose::PunchHeadLeft, KeyPose::PunchHeadRight, KeyPose::PunchChestLeft,
                                         KeyPose::PunchChestRight, KeyPose::Block};
    t = keyPose(m, kPoses[static_cast<std::size_t>(unitOfHash(mix64(h + 1)) * 5)]);
  } else {
    t = m.guardTargets();
    for (std::size_t i = 0; i < t.size(); ++i) t[i] += (unitOfHash(mix64(h + 2 + i)) - 0.5) * 70.0 * kDeg;
  }
  for (const auto& b : m.bones)
    for (int d = 0; d < actuatedDof(b.joint); ++d) {
      auto& v = t[static_cast<std::size_t>(b.first_dof + d)];
      v = std::clamp(v, b.lower[static_cast<std::size_t>(d)], b.upper[static_cast<std::size_t>(d)]);
    }
  const double rail = std::round(unitOfHash(mix64(h + 100)) * 3.0 - 1.5) * 0.7;
  const double crouch = std::round(unitOfHash(mix64(h + 101)) * 3.0 - 1.5) * 0.8;
  return Action::fromTargets(t, {rail, crouch});
}

}  // namespace

Action scenarioAction(const Model& m, Scenario scenario, std::uint64_t seed, int fighter, std::uint32_t frame) {
  switch (scenario) {
    case Scenario::Guard: return Action::guard(m);
    case Scenario::Sparring: return sparring(m, fighter, frame);
    case Scenario::Random: return random(m, seed, fighter, frame);
  }
  return Action::guard(m);
}

}  // namespace kumite
