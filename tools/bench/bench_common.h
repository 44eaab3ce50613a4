#pragma once
// Helpers shared by kumite-bench's subcommands: timing, statistics and a scenario world.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "kumite/sim/world.h"

namespace kumite::bench {

/// Wall-clock seconds since an arbitrary start.
inline double nowSeconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// The q-quantile (0..1) of `v` (nearest rank; v is copied and sorted).
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1)));
  return v[i];
}

/// The machine's load as the timings saw it: "load average A, B, C (1, 5, 15 min), N hardware
/// threads" (from /proc/loadavg; "load average unknown" where there is none).
std::string loadNote();

/// States from `frames` frames of the seeded random scenario at `distance` (arms meet at 0.8 m).
std::vector<MatchState> scenarioStates(const Model& model, int frames, std::uint64_t seed, double distance);

}  // namespace kumite::bench
