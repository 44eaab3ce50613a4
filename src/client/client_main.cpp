#include "client/client_main.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>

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
#include "kumite/command_line.h"
#include "kumite/game/local_session.h"

namespace kumite::client {
namespace {

void printHelp(const ClientOptions& o) {
  // main() has printed the overview of every mode above this.
  std::cout << o.help_text << "\ncontrols (also on the Esc screen):\n";
  for (const auto& [input, action] : controlsHelp(o.swap_buttons)) std::cout << "  " << input << ": " << action << "\n";
  std::cout << "\nEvery match is kept in "
            << (replayFolder() ? replayFolder()->string() : std::string("$XDG_DATA_HOME/kumite/replays")) << " (the last "
            << kKeptReplays << "); play one with 'kumite replay FILE'.\n"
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
  return scriptFrom(all, o.script_start);
}

// Writes `recorder`'s match to `path`, making its folder.
void saveRecordTo(const MatchRecorder& recorder, const std::filesystem::path& path) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot create " + path.parent_path().string() + ": " + ec.message());
  recorder.save(path);
}

// Copies the record a network match saved (`from`) to `to`, making its folder.
std::filesystem::path copyRecord(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code ec;
  if (!std::filesystem::exists(from, ec)) throw std::runtime_error("the match record " + from.string() + " is not written yet");
  if (to.has_parent_path()) std::filesystem::create_directories(to.parent_path(), ec);
  std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) throw std::runtime_error("cannot write " + to.string() + ": " + ec.message());
  return to;
}

// The partner's name on its score panel (short), and what the round is, over the scores.
std::string practicePartnerName(const SparringOptions& p) { return std::string("partner (") + sparringName(p.kind) + ")"; }

std::string practiceLabel(const SparringOptions& p, double punch_every) {
  char buf[96];
  switch (p.kind) {
    case SparringKind::Guard: return "practice: your partner only guards; nothing ends the round";
    case SparringKind::Block: return "practice: your partner only blocks; nothing ends the round";
    case SparringKind::Punch:
      std::snprintf(buf, sizeof buf, "practice: your partner punches every %g s; nothing ends the round", punch_every);
      return buf;
  }
  return "practice";
}

}  // namespace

ModeEnd runSessionWindow(const std::vector<std::string>& window_args, const std::function<Session&()>& make,
                         const std::string& opponent_name, const std::function<bool()>& done,
                         const std::filesystem::path& record_file) {
  const ClientOptions o = parseClientOptions(window_args, settingsPath());
  std::vector<ScriptCommand> script = scriptOf(o);
  if (const auto problem = displayProblem()) {
    std::fprintf(stderr, "kumite: no display available (%s); try --headless --ai LEVEL\n", problem->c_str());
    return ModeEnd(4);
  }
  HitSounds sounds(!o.mute && o.volume > 0);
  Session& session = make();
  ClientApp app(session, nullptr, sounds, o, std::move(script), opponent_name);
  // Network matches and spectators end on the summary too; a network match is not restarted.
  SummaryHooks hooks;
  hooks.can_rematch = false;
  if (!record_file.empty() && replayFolder())
    hooks.save = [record_file, folder = *replayFolder()](const std::string& name) {
      return copyRecord(record_file, summaryRecordPath(name, folder));
    };
  app.setSummary(std::move(hooks));
  ModeEnd end;
  end.code = app.play(done);
  if (app.menuChosen()) end.menu = window_args;
  if (!o.script.empty()) end.script_next = o.script_start + app.scriptClock() + 1;
  return end;
}

ModeEnd runClient(const std::vector<std::string>& args) {
  const ClientOptions o = parseClientOptions(args, settingsPath());
  if (o.help) {
    printHelp(o);
    return {};
  }
  Model model = loadModel(o.data ? std::filesystem::path(*o.data) : defaultDataDir());
  // Practice: nothing ends the round (the score rule's target is out of reach); not kept as a
  // match, since its model is not the one records are played back with.
  if (o.practice || o.tutorial) model.score.points_to_win = std::numeric_limits<std::int32_t>::max();
  std::vector<ScriptCommand> script = scriptOf(o);
  // SFML 2.5 aborts when it cannot open a display: ask Xlib first.
  if (const auto problem = displayProblem()) {
    std::fprintf(stderr, "kumite: no display available (%s); try 'kumite --headless'\n", problem->c_str());
    return ModeEnd(4);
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
  if (o.tutorial) config.sparring = SparringOptions{SparringKind::Guard, 1};  // a partner who stands and guards
  if (o.practice) {
    SparringOptions partner = *o.practice;
    partner.punch_interval = std::max(1, static_cast<int>(std::lround(o.punch_every / model.paper.dt)));
    config.sparring = partner;
  }
  // Every match is recorded: kept in the replays folder (and --record FILE), and read back
  // by the instant replay.
  const std::string opponent = o.tutorial   ? "your partner"
                               : o.practice ? practicePartnerName(*o.practice)
                                            : "AI level " + std::to_string(o.ai_level);
  RecorderSetup rs;
  const char* user = std::getenv("USER");
  rs.names = {user && *user ? user : "player", opponent};
  rs.seed = o.seed;
  rs.start_distance = o.distance;
  rs.recorder = 0;
  RecordKeeper keeper(model, rs, o.practice || o.tutorial ? RecordDestinations{} : RecordDestinations{o.record, replayFolder()},
                      [](const std::string& m) { std::fprintf(stderr, "kumite: %s\n", m.c_str()); });
  LocalSession session(model, config);
  session.setObserver(&keeper);
  InstantReplaySession shown(session, keeper.recorder());
  shown.setAutoReplay(o.replay_hits);
  InstantReplayMode mode(shown, palette(o.palette));
  ClientApp app(shown, &session, sounds, o, std::move(script), opponent);
  app.setMode(&mode);
  if (o.practice) app.setRoundLabel(practiceLabel(*o.practice, o.punch_every));
  Tutorial tutorial(session.localFighter());
  if (o.tutorial) {
    app.setRoundLabel("tutorial: nothing ends the round");
    app.setTutorial(&tutorial);
  }
  SummaryHooks hooks;
  hooks.hardest_hits = [&shown] { return shown.hardestHits(); };
  if (const auto folder = replayFolder())
    hooks.save = [&keeper, folder = *folder](const std::string& name) {
      const std::filesystem::path path = summaryRecordPath(name, folder);
      saveRecordTo(keeper.recorder(), path);
      return path;
    };
  app.setSummary(std::move(hooks));
  ModeEnd end;
  end.code = o.frames ? app.runFrames(*o.frames) : app.play();
  if (app.menuChosen()) end.menu = windowArgs(args);
  if (!o.script.empty()) end.script_next = o.script_start + app.scriptClock() + 1;
  keeper.keep(RecordEnd::Quit, "the player closed the window");
  session.setObserver(nullptr);
  return end;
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
    const std::vector<std::string> window = windowArgs(args);
    mode.insert(mode.end(), window.begin(), window.end());  // the window's options and the script go along
    if (!o.script.empty()) mode.insert(mode.end(), {"--script-start", std::to_string(o.script_start + r.script_frames)});
    const int code = run_mode(mode);
    if (!o.script.empty() || code == 4) return code;  // a scripted run is one pass through the menu
  }
}

int runMenuAfter(const ModeEnd& end, const std::function<int(const std::vector<std::string>&)>& run_mode) {
  std::vector<std::string> menu = end.menu.value_or(std::vector<std::string>{});
  if (end.script_next > 0) menu.insert(menu.end(), {"--script-start", std::to_string(end.script_next)});
  return runMenuLoop(menu, run_mode);
}

std::vector<MenuMode> menuModes() {
  // Hook for the modes other parts add to the main menu, e.g.
  //   {"Watch a match", {"spectate"}}, {"Replays", {"replay"}}
  // (their command lines, as typed after "kumite").
  return {};
}

}  // namespace kumite::client
