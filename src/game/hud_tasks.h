#pragma once
// The HUD's summary of a fighter's two hand tasks, as it travels beside each action (the
// wire's opaque FrameAction::hud, net::kHudBytes bytes) and in the match stream: per hand
// kind u8 (TaskKind), target u8 (HitTarget), position 3 x f32 (display only, so float),
// start_frame u32; little-endian. The wire does not know what a task is: this file does,
// and decoding checks every field (the bytes come from the other side).

#include <array>
#include <cstdint>
#include <span>

#include "kumite/control/task.h"
#include "net/wire.h"

namespace kumite {

/// The bytes of one fighter's tasks, [0] left hand first.
using HudBytes = std::array<std::uint8_t, net::kHudBytes>;

/// The summary of `tasks` (positions rounded to float).
HudBytes encodeHudTasks(const FighterTasks& tasks);

/// The tasks `bytes` summarize (positions widened back to double). Throws DecodeError naming
/// the hand and the field when a kind or target is out of range, a position is not finite, a
/// Punch lacks its target or another kind has one.
FighterTasks decodeHudTasks(std::span<const std::uint8_t, net::kHudBytes> bytes);

}  // namespace kumite
