#pragma once
// The window of both spectator modes (kumite spectate HOST and redis://...): the session is
// shown until the match has been watched to its end, frame --frames is shown, or the window
// closes; then the spectator leaves and its copies (--record, --publish, the replays folder)
// are finished. Only in builds with the window.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "client/client_main.h"
#include "session_runner.h"
#include "stream_outputs.h"

namespace kumite::app {

/// What watching in a window left: how the window ended, the session (null when the window
/// never opened) and whether it stopped at --frames.
template <class S>
struct WatchedInWindow {
  ModeEnd end;
  std::unique_ptr<S> session;
  bool stopped = false;
};

/// Watches with a session S (SpectatorSession, RedisSpectatorSession) built from `config`;
/// `source` names who sends the match ("the host", "the stream").
template <class S, class Config>
WatchedInWindow<S> watchInWindow(const std::vector<std::string>& window_args, const Model& model, const Config& config,
                                 std::uint32_t stop_frame, StreamOutputs* outputs, const std::string& source) {
  WatchedInWindow<S> w;
  const sigset_t stop = blockStopSignals();  // a Ctrl-C still saves the record
  std::unique_ptr<LoggedSession> logged;
  const auto reached = [&] { return stop_frame > 0 && w.session->current().frame >= stop_frame; };
  bool interrupted = false;
  try {
    w.end = client::runSessionWindow(
        window_args,
        [&]() -> Session& {
          w.session = std::make_unique<S>(model, config);
          logged = std::make_unique<LoggedSession>(*w.session, "spectate", [&stop] {
            if (takeStopSignal(stop)) throw Interrupted{};
          });
          return *logged;
        },
        source, [&] { return w.session->finished() || reached(); });
  } catch (const Interrupted&) {
    interrupted = true;
    w.end = ModeEnd(130);
  }
  if (!w.session) return w;
  w.stopped = reached();
  w.session->quit(interrupted ? "interrupted" : "the spectator closed the window");
  logged->pollEvents();
  if (outputs) outputs->finish();
  return w;
}

}  // namespace kumite::app
