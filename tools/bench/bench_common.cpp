#include "bench_common.h"

#include <fstream>
#include <thread>

#include "kumite/sim/scenario.h"

namespace kumite::bench {

std::string loadNote() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  const std::string threads = std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
  if (!(in >> a >> b >> c)) return "load average unknown, " + threads;
  return "load average " + a + ", " + b + ", " + c + " (1, 5, 15 min), " + threads;
}

std::vector<MatchState> scenarioStates(const Model& model, int frames, std::uint64_t seed, double distance) {
  World w(model);
  w.load(initialState(model, distance));
  std::vector<MatchState> out;
  for (int i = 0; i < frames && w.result() == MatchResult::Running; ++i) {
    out.push_back(w.save());
    const std::uint32_t f = w.frame();
    w.step(scenarioAction(model, Scenario::Random, seed, 0, f), scenarioAction(model, Scenario::Random, seed, 1, f));
  }
  return out;
}

}  // namespace kumite::bench
