#include "client/hud_arms.h"

#include <cstdio>

#include "kumite/sim/arm_hits.h"

namespace kumite::client {
namespace {

std::string seconds(int frames, double dt) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", frames * dt);
  return buf;
}

// "left arm WHAT 1.2 s", "right arm ...", "arms WHAT 1.4 s / 0.2 s" or "" from the frames left per arm.
std::string armsLabel(const char* what, int left, int right, double dt) {
  const std::string w = what;
  if (left > 0 && right > 0) return "arms " + w + " " + seconds(left, dt) + " / " + seconds(right, dt);
  if (left > 0) return "left arm " + w + " " + seconds(left, dt);
  if (right > 0) return "right arm " + w + " " + seconds(right, dt);
  return "";
}

}  // namespace

std::string weakArmsLabel(const FighterState& f, std::uint32_t frame, double dt) {
  return armsLabel("weak", armWeakFramesLeft(f, 0, frame), armWeakFramesLeft(f, 1, frame), dt);
}

std::string recoveringArmsLabel(const ScoreParams& rules, const FighterState& f, std::uint32_t frame, double dt) {
  return armsLabel("recovering", armRecoveryFramesLeft(rules, f, 0, frame), armRecoveryFramesLeft(rules, f, 1, frame), dt);
}

}  // namespace kumite::client
