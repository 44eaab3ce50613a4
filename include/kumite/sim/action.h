#pragma once
// What a fighter does in one frame: the 16 joint targets, the rail command and the crouch
// command, stored already quantized so that every mode (local, network, replay) steps on identical inputs.

#include <array>
#include <cstdint>

#include "kumite/sim/bytes.h"
#include "kumite/sim/model.h"

namespace kumite {

/// A fighter's body commands, each a fraction of its speed limit in [-1, 1]: the rail (W/S,
/// positive towards the opponent) and the crouch (the duck and rise keys, negative lowers the
/// pelvis, positive raises it). The planner holds them over its horizon.
struct BodyCommand {
  double rail = 0;    ///< rail velocity command
  double crouch = 0;  ///< crouch velocity command
  /// A bare number is a rail command alone, the crouch held still.
  BodyCommand(double rail_fraction = 0, double crouch_fraction = 0) : rail(rail_fraction), crouch(crouch_fraction) {}
  friend bool operator==(const BodyCommand&, const BodyCommand&) = default;
};

/// One frame's input for one fighter, in fixed point.
struct Action {
  /// Radians per unit of `target`.
  static constexpr double kTargetQuantum = 1e-4;
  /// `rail` full scale: ±kRailScale means ±Rail::speed_max.
  static constexpr int kRailScale = 1000;
  /// `crouch` full scale: ±kCrouchScale means ±Crouch::speed_max.
  static constexpr int kCrouchScale = 1000;

  std::array<std::int16_t, kActuatedDof> target{};  ///< joint targets, units of kTargetQuantum rad
  std::int16_t rail = 0;                            ///< rail velocity command, units of speed_max / kRailScale
  std::int16_t crouch = 0;                          ///< crouch velocity command, units of Crouch::speed_max / kCrouchScale

  /// Quantizes targets (rad) and the body commands (fractions of their speed limits);
  /// values outside the representable range are clamped, NaN becomes 0.
  static Action fromTargets(const std::array<double, kActuatedDof>& radians, BodyCommand command);
  /// The guard pose of `model`, rail at rest.
  static Action guard(const Model& model);
  /// Target `i` in radians.
  double targetRadians(int i) const { return target[static_cast<std::size_t>(i)] * kTargetQuantum; }
  /// All targets in radians.
  std::array<double, kActuatedDof> targetsRadians() const;
  /// The rail command as a fraction of the speed limit, in [-1, 1].
  double railFraction() const;
  /// The crouch command as a fraction of the speed limit, in [-1, 1].
  double crouchFraction() const;
  /// Both body commands.
  BodyCommand body() const { return {railFraction(), crouchFraction()}; }

  friend bool operator==(const Action&, const Action&) = default;
};

/// Appends `a` as 18 little-endian int16: the 16 targets, the rail command, then the crouch
/// command (the one
/// byte layout of an action in state bytes, packets and match records).
inline constexpr int kActionBytes = 2 * (kActuatedDof + 2);
void writeAction(ByteWriter& w, const Action& a);
/// Reads an action written by writeAction, as raw values (callers check ranges).
Action readAction(ByteReader& r);

/// Quantizes one joint angle (rad) to Action units, clamping to the int16 range.
std::int16_t quantizeTarget(double radians);

}  // namespace kumite
