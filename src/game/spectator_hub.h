#pragma once
// The host's spectators (DESIGN.md, "Spectators, streams and replays"): every confirmed frame
// the host steps, with both players' tasks, enters a queue and is released only once
// `delay_s` of wall time has passed (the anti-ghosting rule: a watcher cannot tell a player
// the other's moves in time to matter). Released frames, controls, desyncs and the end go to
// every spectator as the match stream (stream_builder.h), each through its own
// SpectatorChannel: a spectator starts from a snapshot of the newest released state, so
// joining late costs one snapshot, and gets a new one when it reports drift. A spectator that
// stops acknowledging for `max_lag_s` is dropped: the players never wait for anyone watching.
// The same delayed stream can also go to a StreamSink (the host's --publish and --record of
// what spectators see), cut as Redis readers want it: short batches, a snapshot every 5 s.

#include <array>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "game/stream_builder.h"
#include "game/stream_sink.h"
#include "net/spectator_channel.h"
#include "net/transport.h"

namespace kumite {

/// How the host serves spectators.
struct SpectatorHubConfig {
  double delay_s = 2.0;                 ///< wall time between a frame being played and a spectator getting it
  double max_lag_s = 2.0;               ///< a spectator silent on the stream this long is dropped
  double min_resync_s = 1.0;            ///< at most one new snapshot per spectator this often
  StreamBuilderConfig stream{30, 900};  ///< 1 s batches; snapshots only on joining and on request
  StreamBuilderConfig published{};      ///< the sink's stream: 0.5 s batches, a snapshot every 5 s
};

/// What the host's summary says about its spectators.
struct SpectatorTotals {
  int served = 0;  ///< spectators welcomed
  int most_at_once = 0;
  int dropped = 0;                              ///< for falling behind
  int ignored = 0;                              ///< messages a spectator may not send
  int resyncs = 0;                              ///< snapshots sent after a spectator reported drift
  std::vector<net::SpectatorFigures> finished;  ///< every spectator that left, with its figures
};

/// The host's spectator connections and the delayed stream they share.
class SpectatorHub {
 public:
  /// Sends a message to a connection; false when it could not.
  using SendTo = std::function<bool(net::PeerId, const net::Message&)>;
  /// Closes a connection the hub gives up on, with the reason.
  using Drop = std::function<void(net::PeerId, const std::string&)>;

  /// A hub for matches of `model` (which must outlive it).
  SpectatorHub(const Model& model, const SpectatorHubConfig& config, SendTo send, Drop drop);

  /// A welcomed spectator.
  void join(net::PeerId id, const std::string& name, const std::string& address, double now_s);
  /// A spectator's connection ended.
  void leave(net::PeerId id, const std::string& why, double now_s);
  /// Something a spectator sent.
  void onMessage(net::PeerId id, const net::Message& m, double now_s);

  /// The delayed stream also goes to `sink` (which must outlive the hub; null: nowhere).
  /// Set before start().
  void setSink(StreamSink* sink) { sink_ = sink; }

  /// The match begins at `start` (frame 0).
  void start(const StreamHeader& header, const MatchState& start, double now_s);
  /// The host stepped a confirmed frame: both actions, both players' tasks, the state after.
  void played(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks, const MatchState& after,
              double now_s);
  /// The host announced a game speed or pause change.
  void control(const StreamControl& c, double now_s);
  /// The players found a desync.
  void desync(const StreamDesync& d, double now_s);
  /// The match ended; frames after end.final_frame that are still held back are dropped.
  void end(const StreamEnd& e, double now_s);
  /// Releases what the delay allows, sends it, drops spectators that fell behind.
  void pump(double now_s);

  /// Spectators connected.
  int count() const { return static_cast<int>(spectators_.size()); }
  /// True once nothing is left for anyone: the end was released to the sink and every
  /// spectator has acknowledged it (or, without a sink, none is connected).
  bool drained() const;
  /// The lines worth logging since the last call.
  std::vector<std::string> takeLog() { return std::exchange(log_, {}); }
  /// The totals so far, every connected spectator's figures included.
  SpectatorTotals totals(double now_s) const;
  /// The anti-ghosting delay, s.
  double delaySeconds() const { return config_.delay_s; }

 private:
  struct Frame {
    std::array<Action, 2> actions;
    std::array<FighterTasks, 2> tasks;
    MatchState after;
  };
  using Item = std::variant<Frame, StreamControl, StreamDesync, StreamEnd>;
  struct Held {
    double at_s;
    Item item;
  };
  struct Spectator {
    net::SpectatorChannel channel;
    std::unique_ptr<StreamBuilder> builder;  // null until the match begins
    bool header_sent = false;
    double last_resync_s = -1e300;
  };

  void release(const Item& item);
  void startStream(Spectator& s, double now_s);
  void send(Spectator& s, double now_s);
  void announce();
  void feedSink();

  const Model& model_;
  SpectatorHubConfig config_;
  SendTo send_;
  Drop drop_;
  std::map<net::PeerId, Spectator> spectators_;
  std::deque<Held> held_;
  bool started_ = false, ended_ = false;
  StreamHeader header_;
  MatchState released_;           // the newest released state
  StreamControl in_force_;        // the newest released control
  std::optional<StreamEnd> end_;  // once released
  SpectatorTotals totals_;
  std::vector<std::string> log_;
  int announced_ = -1;
  StreamSink* sink_ = nullptr;
  std::unique_ptr<StreamBuilder> sink_builder_;  // null until the match begins (and without a sink)
};

}  // namespace kumite
