// kumite-desync: the desync testing harness. Each subcommand proves one thing about the
// netcode and fails loudly (non-zero exit, a report naming frame and field) when it does not.

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "common.h"
#include "kumite/sim/errors.h"

namespace {

using kumite::desync::Subcommand;

constexpr Subcommand kSubcommands[] = {
    {"synctest", "one process, GGPO's sync test: save, load, roll back and re-simulate every frame", kumite::desync::runSynctest},
    {"match", "two real peers over 127.0.0.1 with a seeded fault script; checks drift, stalls, delay, records",
     kumite::desync::runMatch},
    {"verify", "re-simulate a match record from its actions and check every recorded hash", kumite::desync::runVerify},
    {"dump", "print a state file (bytes or text) in the readable text form", kumite::desync::runDump},
    {"diff", "list what differs between two state files, field by field, largest first", kumite::desync::runDiff},
    {"fields", "list the names of every state field (for --inject and --debug-perturb)", kumite::desync::runFields},
};

void usage() {
  std::cout << "kumite-desync: the desync testing harness\n\nusage: kumite-desync SUBCOMMAND [options]   (SUBCOMMAND --help for "
               "its options)\n\n";
  for (const Subcommand& s : kSubcommands) std::printf("  %-9s %s\n", s.name, s.summary);
  std::cout << "\nexit codes: 0 every check passed, 1 a check failed, 2 bad command line, 3 unreadable or malformed input\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args.front() == "--help" || args.front() == "-h" || args.front() == "help") {
    usage();
    return args.empty() ? kumite::desync::kUsage : 0;
  }
  const Subcommand* sub = nullptr;
  for (const Subcommand& s : kSubcommands)
    if (args.front() == s.name) sub = &s;
  try {
    if (!sub) throw kumite::app::UsageError("unknown subcommand '" + args.front() + "'");
    return sub->run(std::vector<std::string>(args.begin() + 1, args.end()));
  } catch (const kumite::app::UsageError& e) {
    std::fprintf(stderr, "kumite-desync: %s\nTry 'kumite-desync %s--help'.\n", e.what(),
                 sub ? (std::string(sub->name) + " ").c_str() : "");
    return kumite::desync::kUsage;
  } catch (const kumite::DataError& e) {
    std::fprintf(stderr, "kumite-desync: bad data: %s\n", e.what());
    return kumite::desync::kBadInput;
  } catch (const kumite::DecodeError& e) {
    std::fprintf(stderr, "kumite-desync: %s\n", e.what());
    return kumite::desync::kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kumite-desync: %s\n", e.what());
    return kumite::desync::kBadInput;
  }
}
