#pragma once
// Scripted players for `kumite-bench ai --versus`: what a player without a plan does with
// the mouse, click by click, through Session::setTask like the window's clicks. None of them
// steps on the rail (W/S), as a new player does not.
//   spam    a punch every 12 frames (0.4 s), hands and targets in turn: left head, right
//           head, left chest, right chest, ...
//   steady  the same, one punch every 30 frames (1 s)
//   turtle  both hands held as a cover in front of its head (a Move each refreshed every 15
//           frames), and every 60 frames a punch with one hand, hands in turn
//   idle    nothing

#include <string>
#include <vector>

#include "kumite/game/session.h"

namespace kumite::bench {

/// The scripted players' names, in the order the bench runs them.
const std::vector<std::string>& scriptedPlayers();

/// Gives fighter `session.localFighter()` the scripted player `name`'s clicks for the frame
/// the session is at (call once per frame). `world` holds session.current().
void scriptedClicks(const std::string& name, Session& session, const World& world);

}  // namespace kumite::bench
