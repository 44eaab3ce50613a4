#include "client/replay_window.h"

#include <cstdio>

#include "client/client_app.h"
#include "client/display_check.h"
#include "client/replay_mode.h"
#include "game/replay_timeline.h"
#include "kumite/command_line.h"

namespace kumite::client {

int runReplayWindow(const std::vector<std::string>& window_args, const Model& model,
                    const std::shared_ptr<const ReplayTimeline>& timeline, const ReplaySessionConfig& config) {
  const ClientOptions o = parseClientOptions(window_args);
  std::vector<ScriptCommand> script;
  if (!o.script.empty()) {
    try {
      script = scriptFrom(loadScript(o.script), o.script_start);  // from the main menu: the rest of its script
    } catch (const ScriptError& e) {
      throw UsageError(std::string("--script ") + e.what());
    }
  }
  if (const auto problem = displayProblem()) {
    std::fprintf(stderr, "kumite: no display available (%s); try 'kumite replay FILE --headless'\n", problem->c_str());
    return 4;
  }
  HitSounds sounds(!o.mute);
  ReplaySession session(model, timeline, config);
  const auto& names = timeline->header().names;
  ReplayMode mode(session, palette(o.palette), names);
  ClientApp app(session, nullptr, sounds, o, std::move(script), names[static_cast<std::size_t>(1 - session.localFighter())]);
  app.setMode(&mode);
  const int code = o.frames ? app.runFrames(*o.frames) : app.play();
  if (mode.slowestSeekMs() > 0) std::fprintf(stderr, "kumite: slowest seek %.1f ms\n", mode.slowestSeekMs());
  return code;
}

}  // namespace kumite::client
