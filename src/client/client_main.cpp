#include "client/client_main.h"

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/cli.h"
#include "client/client_app.h"
#include "client/client_options.h"
#include "client/display_check.h"
#include "client/help_text.h"
#include "client/hit_sound.h"
#include "client/instant_replay_mode.h"
#include "client/script.h"
#include "game/instant_replay.h"
#include "game/record_keeper.h"
#include "game/replay_folder.h"
#include "kumite/game/local_session.h"

namespace kumite::client {
namespace {

void printHelp(const ClientOptions& o) {
  std::cout << "kumite: a two-player martial-arts game with intelligent middle-level control\n\n"
               "usage: kumite [options]          a match against the AI in a window\n"
               "       kumite --headless --help  a match without a window\n\n"
            << o.help_text << "\ncontrols (also on the Esc screen):\n";
  for (const auto& [input, action] : controlsHelp(o.swap_buttons)) std::cout << "  " << input << ": " << action << "\n";
  std::cout << "\nEvery match is kept in " << (replayFolder() ? replayFolder()->string() : std::string("$XDG_DATA_HOME/kumite/replays"))
            << " (the last " << kKeptReplays << "); play one with 'kumite replay FILE'.\n"
            << "\nexit codes: 0 done, 1 error, 2 bad command line or script, 3 bad data, 4 no display\n";
}

std::vector<ScriptCommand> scriptOf(const ClientOptions& o) {
  if (o.script.empty()) return {};
  try {
    return loadScript(o.script);
  } catch (const ScriptError& e) {
    throw app::UsageError(std::string("--script ") + e.what());
  }
}

}  // namespace

int runSessionWindow(const std::vector<std::string>& window_args, const std::function<Session&()>& make,
                     const std::string& opponent_name) {
  const ClientOptions o = parseClientOptions(window_args);
  if (o.frames) throw app::UsageError("--frames and --screenshot step a local match; a network match runs in real time");
  std::vector<ScriptCommand> script = scriptOf(o);
  if (const auto problem = displayProblem()) {
    std::fprintf(stderr, "kumite: no display available (%s); try --headless --ai LEVEL\n", problem->c_str());
    return 4;
  }
  HitSounds sounds(!o.mute);
  Session& session = make();
  ClientApp app(session, nullptr, sounds, o, std::move(script), opponent_name);
  return app.play();
}

int runClient(const std::vector<std::string>& args) {
  const ClientOptions o = parseClientOptions(args);
  if (o.help) {
    printHelp(o);
    return 0;
  }
  const Model model = loadModel(o.data ? std::filesystem::path(*o.data) : defaultDataDir());
  std::vector<ScriptCommand> script;
  if (!o.script.empty()) {
    try {
      script = loadScript(o.script);
    } catch (const ScriptError& e) {
      throw app::UsageError(std::string("--script ") + e.what());
    }
  }
  // SFML 2.5 aborts when it cannot open a display: ask Xlib first.
  if (const auto problem = displayProblem()) {
    std::fprintf(stderr, "kumite: no display available (%s); try 'kumite --headless'\n", problem->c_str());
    return 4;
  }
  HitSounds sounds(!o.mute);
  LocalSessionConfig config;
  config.ai_level = o.ai_level;
  config.seed = o.seed;
  config.start_distance = o.distance;
  config.game_speed = o.speed;
  // Stepped runs (--frames, screenshots, tests) plan by generations only, so every run of the
  // same command shows the same frames; live play caps planning by wall time instead.
  config.wall_clock_cap = !o.frames.has_value();
  // Every match is recorded: kept in the replays folder (and --record FILE), and read back
  // by the instant replay.
  const std::string opponent = "AI level " + std::to_string(o.ai_level);
  RecorderSetup rs;
  const char* user = std::getenv("USER");
  rs.names = {user && *user ? user : "player", opponent};
  rs.seed = o.seed;
  rs.start_distance = o.distance;
  rs.recorder = 0;
  RecordKeeper keeper(model, rs, {o.record, replayFolder()}, [](const std::string& m) { std::fprintf(stderr, "kumite: %s\n", m.c_str()); });
  LocalSession session(model, config);
  session.setObserver(&keeper);
  InstantReplaySession shown(session, keeper.recorder());
  shown.setAutoReplay(o.replay_hits);
  InstantReplayMode mode(shown, palette(o.palette));
  ClientApp app(shown, &session, sounds, o, std::move(script), opponent);
  app.setMode(&mode);
  const int code = o.frames ? app.runFrames(*o.frames) : app.play();
  keeper.keep(RecordEnd::Quit, "the player closed the window");
  session.setObserver(nullptr);
  return code;
}

}  // namespace kumite::client
