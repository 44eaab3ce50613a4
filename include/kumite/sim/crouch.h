#pragma once
// The crouch rule: how one substep moves the pelvis's vertical travel (Model::crouch). A pure
// function of the state's crouch position and speed and the action's command, so it is part
// of the deterministic step and testable on its own.

#include "kumite/sim/model.h"

namespace kumite {

/// One fighter's vertical travel: offset of the pelvis from standing and its speed.
struct CrouchMotion {
  double pos = 0;  ///< m, within [Crouch::lower, Crouch::upper]
  double vel = 0;  ///< m/s, within ±Crouch::speed_max
};

/// `m` after a substep of `h` seconds under `command` (fraction of speed_max, clamped to
/// [-1, 1]): the speed moves towards command * speed_max by at most accel_max * h, the
/// position by the new speed; at a limit the position stops there and a speed into it is 0.
CrouchMotion stepCrouch(const Crouch& crouch, CrouchMotion m, double command, double h);

}  // namespace kumite
