#pragma once
// What a fighter does in one frame: the 16 joint targets and the rail command, stored
// already quantized so that every mode (local, network, replay) steps on identical inputs.

#include <array>
#include <cstdint>

#include "kumite/sim/bytes.h"
#include "kumite/sim/model.h"

namespace kumite {

/// One frame's input for one fighter, in fixed point.
struct Action {
  /// Radians per unit of `target`.
  static constexpr double kTargetQuantum = 1e-4;
  /// `rail` full scale: ±kRailScale means ±Rail::speed_max.
  static constexpr int kRailScale = 1000;

  std::array<std::int16_t, kActuatedDof> target{};  ///< joint targets, units of kTargetQuantum rad
  std::int16_t rail = 0;                            ///< rail velocity command, units of speed_max / kRailScale

  /// Quantizes targets (rad) and a rail command in [-1, 1] (fraction of the speed limit);
  /// values outside the representable range are clamped, NaN becomes 0.
  static Action fromTargets(const std::array<double, kActuatedDof>& radians, double rail_fraction);
  /// The guard pose of `model`, rail at rest.
  static Action guard(const Model& model);
  /// Target `i` in radians.
  double targetRadians(int i) const { return target[static_cast<std::size_t>(i)] * kTargetQuantum; }
  /// All targets in radians.
  std::array<double, kActuatedDof> targetsRadians() const;
  /// The rail command as a fraction of the speed limit, in [-1, 1].
  double railFraction() const;

  friend bool operator==(const Action&, const Action&) = default;
};

/// Appends `a` as 17 little-endian int16: the 16 targets, then the rail command (the one
/// byte layout of an action in state bytes, packets and match records).
void writeAction(ByteWriter& w, const Action& a);
/// Reads an action written by writeAction, as raw values (callers check ranges).
Action readAction(ByteReader& r);

/// Quantizes one joint angle (rad) to Action units, clamping to the int16 range.
std::int16_t quantizeTarget(double radians);

}  // namespace kumite
