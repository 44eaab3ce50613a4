// kumite-bench: benchmarks that print numbers (and JSON with --json).

#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "../../src/app/cli.h"
#include "bench_cmaes.h"
#include "bench_control.h"
#include "bench_physics.h"
#include "bench_replay.h"
#include "kumite/sim/errors.h"
#include "kumite/version.h"

namespace {

using Bench = std::function<int(const std::vector<std::string>&)>;

const std::map<std::string, std::pair<Bench, const char*>>& benches() {
  static const std::map<std::string, std::pair<Bench, const char*>> kBenches = {
      {"cmaes", {kumite::bench::runCmaesBench, "CMA-ES evaluations to reach 1e-10 on test functions"}},
      {"physics", {kumite::bench::runPhysicsBench, "us per frame, substep and state load of the two-fighter world"}},
      {"substeps", {kumite::bench::runSubstepsBench, "accuracy and stability of each substep count"}},
      {"planner", {kumite::bench::runPlannerBench, "planning ms per frame at the paper's budget, 1 and 2 threads"}},
      {"quality", {kumite::bench::runQualityBench, "Move and Punch quality over seeded trials"}},
      {"ai", {kumite::bench::runAiBench, "round robin of the AI levels"}},
      {"seek", {kumite::bench::runSeekBench, "replay seek ms anywhere in a 100-point match, with and without keyframes"}},
      {"tradeoff", {kumite::bench::runTradeoffBench, "speed and quality of every [rollouts] configuration side by side"}},
  };
  return kBenches;
}

void usage() {
  std::cout << "usage: kumite-bench SUBCOMMAND [options]   (SUBCOMMAND --help for its options)\n\n";
  for (const auto& [name, b] : benches()) std::printf("  %-10s %s\n", name.c_str(), b.second);
}

}  // namespace

int main(int argc, char** argv) {
  if (kumite::wantsVersion(std::vector<std::string>(argv + 1, argv + argc))) {
    std::cout << kumite::versionLine("kumite-bench") << "\n";
    return 0;
  }
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    usage();
    return argc < 2 ? 2 : 0;
  }
  const auto it = benches().find(argv[1]);
  if (it == benches().end()) {
    std::vector<std::string> names;
    for (const auto& entry : benches()) names.push_back(entry.first);
    const std::string near = kumite::app::nearestWord(argv[1], names);
    std::fprintf(stderr, "kumite-bench: unknown subcommand '%s'%s\n", argv[1],
                 near.empty() ? "" : ("; did you mean 'kumite-bench " + near + "'?").c_str());
    usage();
    return 2;
  }
  try {
    return it->second.first(std::vector<std::string>(argv + 2, argv + argc));
  } catch (const kumite::app::UsageError& e) {
    std::fprintf(stderr, "kumite-bench %s: %s\n", argv[1], e.what());
    return 2;
  } catch (const kumite::DataError& e) {
    std::fprintf(stderr, "kumite-bench: bad data: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kumite-bench: %s\n", e.what());
    return 1;
  }
}
