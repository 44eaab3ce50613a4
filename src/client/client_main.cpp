#include "client/client_main.h"

#include <cstdio>
#include <iostream>

#include "app/cli.h"
#include "client/client_app.h"
#include "client/client_options.h"
#include "client/display_check.h"
#include "client/help_text.h"
#include "client/hit_sound.h"
#include "client/script.h"
#include "kumite/game/local_session.h"

namespace kumite::client {
namespace {

void printHelp(const ClientOptions& o) {
  std::cout << "kumite: a two-player martial-arts game with intelligent middle-level control\n\n"
               "usage: kumite [options]          a match against the AI in a window\n"
               "       kumite --headless --help  a match without a window\n\n"
            << o.help_text << "\ncontrols (also on the Esc screen):\n";
  for (const auto& [input, action] : controlsHelp(o.swap_buttons)) std::cout << "  " << input << ": " << action << "\n";
  std::cout << "\nexit codes: 0 done, 1 error, 2 bad command line or script, 3 bad data, 4 no display\n";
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
                     const std::string& opponent_name, const std::function<bool()>& done) {
  const ClientOptions o = parseClientOptions(window_args);
  std::vector<ScriptCommand> script = scriptOf(o);
  if (const auto problem = displayProblem()) {
    std::fprintf(stderr, "kumite: no display available (%s); try --headless --ai LEVEL\n", problem->c_str());
    return 4;
  }
  HitSounds sounds(!o.mute);
  Session& session = make();
  ClientApp app(session, nullptr, sounds, o, std::move(script), opponent_name);
  return app.play(done);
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
  LocalSession session(model, config);
  ClientApp app(session, &session, sounds, o, std::move(script), "AI level " + std::to_string(o.ai_level));
  return o.frames ? app.runFrames(*o.frames) : app.play();
}

}  // namespace kumite::client
