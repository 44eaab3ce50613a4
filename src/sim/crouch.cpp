#include "kumite/sim/crouch.h"

#include <algorithm>
#include <cmath>

namespace kumite {

CrouchMotion stepCrouch(const Crouch& crouch, CrouchMotion m, double command, double h) {
  if (std::isnan(command)) command = 0;
  const double wanted = std::clamp(command, -1.0, 1.0) * crouch.speed_max;
  const double dv_max = crouch.accel_max * h;
  m.vel += std::clamp(wanted - m.vel, -dv_max, dv_max);
  m.vel = std::clamp(m.vel, -crouch.speed_max, crouch.speed_max);
  m.pos += m.vel * h;
  if (m.pos <= crouch.lower) {
    m.pos = crouch.lower;
    m.vel = std::max(m.vel, 0.0);
  } else if (m.pos >= crouch.upper) {
    m.pos = crouch.upper;
    m.vel = std::min(m.vel, 0.0);
  }
  return m;
}

}  // namespace kumite
