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

}  // namespace

std::string weakArmsLabel(const FighterState& f, std::uint32_t frame, double dt) {
  const int left = armWeakFramesLeft(f, 0, frame), right = armWeakFramesLeft(f, 1, frame);
  if (left > 0 && right > 0) return "arms weak " + seconds(left, dt) + " / " + seconds(right, dt);
  if (left > 0) return "left arm weak " + seconds(left, dt);
  if (right > 0) return "right arm weak " + seconds(right, dt);
  return "";
}

}  // namespace kumite::client
