#pragma once
// Scripted and seeded-random action sources: the one scenario library that the tests, the
// headless runner, the benchmarks and the harness share (as Box2D's shared/ does).
// Every action is a pure function of (scenario, seed, fighter, frame): no hidden state.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "kumite/sim/action.h"
#include "kumite/sim/model.h"

namespace kumite {

/// A named way of producing both fighters' actions without a planner.
enum class Scenario {
  Guard,     ///< both hold the guard pose, rail at rest
  Sparring,  ///< scripted: step in, punch head and chest with either hand, duck, block, rise, step out
  Random,    ///< seeded random poses around the guard, punches, rail and crouch moves
};

/// The scenario's name as the command line spells it ("guard", "sparring", "random").
std::string scenarioName(Scenario s);
/// Parses a command-line name; nullopt if unknown.
std::optional<Scenario> parseScenario(const std::string& name);

/// Hand-made key poses (actuator targets in rad) used by the scripted scenarios.
enum class KeyPose { Guard, PunchHeadLeft, PunchHeadRight, PunchChestLeft, PunchChestRight, Block };

/// The targets of a key pose for `model` (bones looked up by name; clamped to limits).
std::array<double, kActuatedDof> keyPose(const Model& model, KeyPose pose);

/// Fighter `fighter`'s action at `frame` in `scenario` (seed matters for Random only).
Action scenarioAction(const Model& model, Scenario scenario, std::uint64_t seed, int fighter, std::uint32_t frame);

/// SplitMix64: a small, fast, portable mixing function for seeded randomness.
std::uint64_t mix64(std::uint64_t x);

/// A mixed hash (mix64) as a uniform number in [0, 1): its top 53 bits.
inline double unitOfHash(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

}  // namespace kumite
