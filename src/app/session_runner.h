#pragma once
// What the network commands (host, join, spectate) share around a session: taking the
// window's own options out of the command line, copying a session's log to stderr, and the
// window wrapper that does so while the window drains the events.

#include <cstdio>
#include <functional>
#include <signal.h>
#include <string>
#include <utility>
#include <vector>

#include "kumite/game/session.h"

namespace kumite::app {

/// `args` (after the subcommand) split into the command's own options and the window's
/// (--size, --palette, --script, --screenshot, --swap-buttons, --mute, --no-hud, with their values).
void splitWindowArgs(const std::vector<std::string>& args, std::vector<std::string>& own, std::vector<std::string>& window);

/// SIGINT, SIGTERM and SIGHUP are taken by polling, not by a handler, so a Ctrl-C (or a closed
/// terminal) still says goodbye, saves the record and removes the router's port mapping:
/// blocks them (before any thread starts, so every thread inherits the mask) and returns the set.
sigset_t blockStopSignals();
/// True (and the signal consumed) when one of `stop` is pending.
bool takeStopSignal(const sigset_t& stop);
/// Thrown out of a window's loop by a stop signal, so the window closes and the session ends
/// (goodbye, record) on the way out.
struct Interrupted {};

/// Prints every event of `session` but hits to stderr as "kumite WHO: text" (nothing when quiet).
void printEvents(Session& session, const char* who, bool quiet);

/// A session shown in a window: everything passes through, and each event but hits is also
/// copied to stderr, so the terminal keeps the log (the port, refusals, desyncs).
class LoggedSession final : public Session {
 public:
  /// Wraps `s` (which must outlive the wrapper); lines start with "kumite WHO:". `before_update`,
  /// when given, runs before each update (it may throw to leave the window's loop).
  LoggedSession(Session& s, const char* who, std::function<void()> before_update = {})
      : s_(s), who_(who), before_update_(std::move(before_update)) {}
  void update(double wall_seconds) override {
    if (before_update_) before_update_();
    s_.update(wall_seconds);
  }
  std::vector<SessionEvent> pollEvents() override {
    auto events = s_.pollEvents();
    for (const SessionEvent& e : events)
      if (e.kind != SessionEvent::Kind::Hit) std::fprintf(stderr, "kumite %s: %s\n", who_, e.text.c_str());
    return events;
  }
  const Model& model() const override { return s_.model(); }
  const MatchState& current() const override { return s_.current(); }
  const MatchState& previous() const override { return s_.previous(); }
  double blend() const override { return s_.blend(); }
  int localFighter() const override { return s_.localFighter(); }
  std::array<FighterTasks, 2> tasks() const override { return s_.tasks(); }
  SessionStatus status() const override { return s_.status(); }
  void setTask(int hand, const Task& task) override { s_.setTask(hand, task); }
  void setRail(double fraction) override { s_.setRail(fraction); }
  void setCrouch(double fraction) override { s_.setCrouch(fraction); }
  void setPaused(bool paused) override { s_.setPaused(paused); }
  bool paused() const override { return s_.paused(); }
  void setGameSpeed(double speed) override { s_.setGameSpeed(speed); }
  double gameSpeed() const override { return s_.gameSpeed(); }
  void restart() override { s_.restart(); }

 private:
  Session& s_;
  const char* who_;
  std::function<void()> before_update_;
};

}  // namespace kumite::app
