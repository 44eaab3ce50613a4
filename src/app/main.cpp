// kumite: the game's one program. Subcommands pick the mode; every mode has --help.

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "headless.h"
#include "kumite/sim/errors.h"
#include "kumite/version.h"
#include "peer_main.h"
#include "redis_spectate_main.h"
#include "replay_main.h"
#include "spectate_main.h"
#if KUMITE_HAS_CLIENT
#include "client/client_main.h"
#endif

namespace {

/// One subcommand: `kumite NAME ...`; `run` gets the whole command line after the program name.
struct Command {
  std::string name;
  std::string usage;  ///< what follows "kumite" in the usage lines
  std::string summary;
  kumite::ModeEnd (*run)(const std::vector<std::string>&);
};

// A redis:// address watches the stream published there; anything else is the host itself.
kumite::ModeEnd runSpectateCommand(const std::vector<std::string>& args) {
  if (kumite::app::isRedisSpectate(args)) return kumite::app::runRedisSpectate(args);
  return kumite::app::runSpectate(args);
}

// A replay's window has no match summary, so it never asks for the menu.
kumite::ModeEnd runReplayCommand(const std::vector<std::string>& args) { return kumite::ModeEnd(kumite::app::runReplay(args)); }

const std::vector<Command>& commands() {
  static const std::vector<Command> kCommands = {
      {"host", "host [--port P] [--headless --ai LEVEL]", "internet play: wait for a joiner", kumite::app::runPeer},
      {"join", "join HOST[:PORT] [--headless --ai LEVEL]", "internet play: join a host", kumite::app::runPeer},
      {"spectate", "spectate HOST[:PORT] | redis://HOST[:PORT]/MATCH", "watch a hosted match, or one published to Redis",
       runSpectateCommand},
      {"replay", "replay FILE [--headless]", "play back (or re-simulate) a match record", runReplayCommand},
  };
  return kCommands;
}

void printOverview() {
  std::cout << "kumite: a two-player martial-arts game with intelligent middle-level control\n\n"
               "usage:\n";
  const auto line = [](const std::string& usage, const std::string& summary) {
    std::printf("  kumite %-52s %s\n", usage.c_str(), summary.c_str());
  };
#if KUMITE_HAS_CLIENT
  line("", "the main menu: play the AI, host, join, settings");
  line("--ai LEVEL [options]", "a match against the AI in a window, without the menu");
#endif
  line("--headless [--frames N] [--seed S] [--ai LEVEL]", "a match without a window");
  for (const auto& c : commands()) line(c.usage, c.summary);
  line("--version", "print the version and exit");
  std::cout << "\nEvery mode has --help (e.g. 'kumite host --help'); every program accepts --data DIR.\n";
}

/// The first word is not an option, so it must name a command.
const Command& commandNamed(const std::string& word) {
  std::vector<std::string> names;
  for (const auto& c : commands()) {
    if (c.name == word) return c;
    names.push_back(c.name);
  }
  std::string message = "unknown command '" + word + "'";
  const std::string near = kumite::app::nearestWord(word, names);
  if (!near.empty()) {
    message += "; did you mean 'kumite " + near + "'?";
  } else {
    message += " (commands:";
    for (const auto& n : names) message += " " + n;
    message += ")";
  }
  throw kumite::app::UsageError(message);
}

#if KUMITE_HAS_CLIENT
int fromMenu(const std::vector<std::string>& args);
#endif

// What follows a mode: Menu on the summary of a window started from the command line opens
// the main menu, as it is after a match the menu started (where the menu loop shows itself
// again); `menu_started`: the main menu chose this command line.
int after(const kumite::ModeEnd& end, bool menu_started) {
#if KUMITE_HAS_CLIENT
  if (end.menu && !menu_started) return kumite::client::runMenuAfter(end, fromMenu);
#else
  (void)menu_started;
#endif
  return end.code;
}

int run(const std::vector<std::string>& args, bool menu_started) {
  if (kumite::wantsVersion(args)) {
    std::cout << kumite::versionLine("kumite") << "\n";
    return 0;
  }
  if (!args.empty() && !args.front().empty() && args.front()[0] != '-')
    return after(commandNamed(args.front()).run(args), menu_started);
  bool headless = false, help = false;
  for (const auto& a : args) {
    headless |= a == "--headless";
    help |= a == "--help" || a == "-h";
  }
  if (headless) return kumite::app::runHeadless(args);
  if (help) printOverview();
#if KUMITE_HAS_CLIENT
  // No mode named: the main menu, which hands back a mode's command line to run here.
  if (kumite::client::menuFirst(args)) return kumite::client::runMenuLoop(args, fromMenu);
  if (help) std::cout << "\n";
  return after(kumite::client::runClient(args), menu_started);  // the main job: a local match against the AI
#else
  if (help) return 0;
  throw kumite::app::UsageError("this build has no window: use --headless, or a command with --headless");
#endif
}

#if KUMITE_HAS_CLIENT
// The dispatcher the main menu runs its choice with.
int fromMenu(const std::vector<std::string>& args) { return run(args, true); }
#endif

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc), false);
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
