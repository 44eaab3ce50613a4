#pragma once
// The HUD's summary of a fighter's two hand tasks, as it travels beside each action (the
// wire's opaque FrameAction::hud, net::kHudBytes bytes) and in the match stream: per hand
// kind u8 (TaskKind), target u8 (HitTarget), position 3 x f32 (display only, so float),
// start_frame u32, then the curved punch's path as a PathBytes; little-endian (55 bytes per
// hand). The wire does not know what a task is: this file does, and decoding checks every
// field (the bytes come from the other side).
//
// PathBytes (here and in the match stream's tasks): size u8 (0: no path, a straight punch;
// else kPathPoints), then kPathPoints waypoints of 3 x i16 (mm in the puncher's frame,
// PunchPath; each within ±30000, and all 0 when size is 0)                     (37 bytes)

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "kumite/control/task.h"
#include "kumite/sim/bytes.h"
#include "net/wire.h"

namespace kumite {

/// Bytes of one PathBytes.
inline constexpr std::size_t kPathBytes = 1 + kPathPoints * 3 * 2;

/// Appends `path` as PathBytes.
void writePunchPath(ByteWriter& w, const PunchPath& path);
/// Reads PathBytes; fails `r` naming `where` on a size that is not 0 or kPathPoints, a
/// waypoint out of range, or waypoints without a path.
PunchPath readPunchPath(ByteReader& r, const std::string& where);
/// What is wrong with `task`'s path for its kind (a path only on a Punch; waypoints in range):
/// empty when nothing.
std::string punchPathProblem(const Task& task);

/// The bytes of one fighter's tasks, [0] left hand first.
using HudBytes = std::array<std::uint8_t, net::kHudBytes>;

/// The summary of `tasks` (positions rounded to float).
HudBytes encodeHudTasks(const FighterTasks& tasks);

/// The tasks `bytes` summarize (positions widened back to double). Throws DecodeError naming
/// the hand and the field when a kind or target is out of range, a position is not finite, a
/// Punch lacks its target or another kind has one, or the path breaks a rule of PathBytes or
/// is on a task other than a Punch.
FighterTasks decodeHudTasks(std::span<const std::uint8_t, net::kHudBytes> bytes);

}  // namespace kumite
