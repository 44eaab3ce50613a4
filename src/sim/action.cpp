#include "kumite/sim/action.h"

#include <algorithm>
#include <cmath>

namespace kumite {

std::int16_t quantizeTarget(double radians) {
  if (std::isnan(radians)) return 0;
  const double units = std::clamp(std::round(radians / Action::kTargetQuantum), -32767.0, 32767.0);
  return static_cast<std::int16_t>(units);
}

namespace {

std::int16_t quantizeFraction(double fraction, int scale) {
  if (std::isnan(fraction)) return 0;
  return static_cast<std::int16_t>(std::clamp(std::round(fraction * scale), -double(scale), double(scale)));
}

}  // namespace

Action Action::fromTargets(const std::array<double, kActuatedDof>& radians, BodyCommand command) {
  Action a;
  for (std::size_t i = 0; i < radians.size(); ++i) a.target[i] = quantizeTarget(radians[i]);
  a.rail = quantizeFraction(command.rail, kRailScale);
  a.crouch = quantizeFraction(command.crouch, kCrouchScale);
  return a;
}

Action Action::guard(const Model& model) { return fromTargets(model.guardTargets(), 0.0); }

std::array<double, kActuatedDof> Action::targetsRadians() const {
  std::array<double, kActuatedDof> r{};
  for (int i = 0; i < kActuatedDof; ++i) r[static_cast<std::size_t>(i)] = targetRadians(i);
  return r;
}

double Action::railFraction() const { return std::clamp(rail / double(kRailScale), -1.0, 1.0); }

double Action::crouchFraction() const { return std::clamp(crouch / double(kCrouchScale), -1.0, 1.0); }

}  // namespace kumite
