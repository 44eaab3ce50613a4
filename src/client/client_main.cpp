#include "client/client_main.h"

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "kumite/command_line.h"
#include "client/client_app.h"
#include "client/client_options.h"
#include "client/display_check.h"
#include "client/help_text.h"
#include "client/hit_sound.h"
#include "client/instant_replay_mode.h"
#include "client/menu_window.h"
#include "client/script.h"
#include "client/settings_file.h"
#include "game/instant_replay.h"
#include "game/record_keeper.h"
#include "game/replay_folder.h"
#include "kumite/game/local_session.h"

namespace kumite::client {
namespace {

void printHelp(const ClientOptions& o) {
  // main() has printed the overview of every mode above this.
  std::cout << o.help_text << "\ncontrols (also on the Esc screen):\n";
  for (const auto& [input, action] : controlsHelp(o.swap_buttons)) std::cout << "  " << input << ": " << action << "\n";
  std::cout << "\nEvery match is kept in " << (replayFolder() ? replayFolder()->string() : std::string("$XDG_DATA_HOME/kumite/replays"))
            << " (the last " << kKeptReplays << "); play one with 'kumite replay FILE'.\n"
            << "\nexit codes: 0 done, 1 error, 2 bad command line or script, 3 bad data, 4 no display\n";
}

std::vector<ScriptCommand> scriptOf(const ClientOptions& o) {
  if (o.script.empty()) return {};
  std::vector<ScriptCommand> all;
  try {
    all = loadScript(o.script);
  } catch (const ScriptError& e) {
    throw UsageError(std::string("--script ") + e.what());
  }
  // --script-start F (from the menu): the frames before F were the menu's; F is frame 0.
  std::vector<ScriptCommand> rest;
  for (ScriptCommand c : all)
    if (c.frame >= o.script_start) {
      c.frame -= o.script_start;
      rest.push_back(c);
    }
  return rest;
}

}  // namespace

int runSessionWindow(const std::vector<std::string>& window_args, const std::function<Session&()>& make,
                     const std::string& opponent_name, const std::function<bool()>& done) {
  const ClientOptions o = parseClientOptions(window_args, settingsPath());
  std::vector<ScriptCommand> script = scriptOf(o);
  if (const auto problem = displayProblem()) {
    std::fprintf(stderr, "kumite: no display available (%s); try --headless --ai LEVEL\n", problem->c_str());
    return 4;
  }
  HitSounds sounds(!o.mute && o.volume > 0);
  Session& session = make();
  ClientApp app(session, nullptr, sounds, o, std::move(script), opponent_name);
  return app.play(done);
}

int runClient(const std::vector<std::string>& args) {
  const ClientOptions o = parseClientOptions(args, settingsPath());
  if (o.help) {
    printHelp(o);
    return 0;
  }
  const Model model = loadModel(o.data ? std::filesystem::path(*o.data) : defaultDataDir());
  std::vector<ScriptCommand> script = scriptOf(o);
  // SFML 2.5 aborts when it cannot open a display: ask Xlib first.
  if (const auto problem = displayProblem()) {
    std::fprintf(stderr, "kumite: no display available (%s); try 'kumite --headless'\n", problem->c_str());
    return 4;
  }
  HitSounds sounds(!o.mute && o.volume > 0);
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

namespace kumite::client {

int runMenuLoop(const std::vector<std::string>& args, const std::function<int(const std::vector<std::string>&)>& run_mode) {
  for (;;) {
    // Read again each time: the settings page and the last match may have changed the file.
    const ClientOptions o = parseClientOptions(args, settingsPath());
    const std::vector<ScriptCommand> script = scriptOf(o);
    if (const auto problem = displayProblem()) {
      std::fprintf(stderr, "kumite: no display available (%s); try 'kumite --headless'\n", problem->c_str());
      return 4;
    }
    const MenuResult r = runMenu(o, script, menuModes());
    if (!r.mode) return 0;
    std::vector<std::string> mode = *r.mode;
    mode.insert(mode.end(), args.begin(), args.end());  // the window's options and the script go along
    if (!o.script.empty()) mode.insert(mode.end(), {"--script-start", std::to_string(o.script_start + r.script_frames)});
    const int code = run_mode(mode);
    if (!o.script.empty() || code == 4) return code;  // a scripted run is one pass through the menu
  }
}

std::vector<MenuMode> menuModes() {
  // Hook for the modes other parts add to the main menu, e.g.
  //   {"Watch a match", {"spectate"}}, {"Replays", {"replay"}}
  // (their command lines, as typed after "kumite").
  return {};
}

}  // namespace kumite::client
