// kumite: the game's one program. Subcommands pick the mode; every mode has --help.

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "headless.h"
#include "peer_main.h"
#include "redis_spectate_main.h"
#include "kumite/sim/errors.h"
#if KUMITE_HAS_CLIENT
#include "client/client_main.h"
#endif

namespace {

[[maybe_unused]] void usage() {
  std::cout << "kumite: a two-player martial-arts game with intelligent middle-level control\n\n"
               "usage:\n"
               "  kumite --headless [--frames N] [--seed S] [--scenario NAME]   a match without a window\n"
               "  kumite --headless --help                                     every option of a headless match\n"
               "  kumite host [--port P] [--headless --ai LEVEL]               internet play: wait for a joiner\n"
               "  kumite join HOST[:PORT] [--headless --ai LEVEL]              internet play: join a host\n"
               "  kumite spectate redis://HOST[:PORT]/MATCH --headless         watch a match published to Redis\n\n"
               "Every program accepts --data DIR to use another data folder.\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (!args.empty() && (args.front() == "host" || args.front() == "join")) return kumite::app::runPeer(args);
    if (kumite::app::isRedisSpectate(args)) return kumite::app::runRedisSpectate(args);
    bool headless = false;
    for (const auto& a : args) headless |= a == "--headless";
    if (headless) return kumite::app::runHeadless(args);
#if KUMITE_HAS_CLIENT
    return kumite::client::runClient(args);  // the main job: a local match against the AI in a window
#else
    usage();
    return 2;
#endif
  } catch (const kumite::app::UsageError& e) {
    std::fprintf(stderr, "kumite: %s\nTry 'kumite --help'.\n", e.what());
    return 2;
  } catch (const kumite::DataError& e) {
    std::fprintf(stderr, "kumite: bad data: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kumite: %s\n", e.what());
    return 1;
  }
}
