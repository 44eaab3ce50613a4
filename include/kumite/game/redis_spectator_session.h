#pragma once
// The Redis spectator backend of Session: watches a match from a Redis stream (the host's
// --publish, read from the primary or any replica) instead of from the host. It starts at the
// stream's latest snapshot (or frame 0), follows with a real World at the game speed, checks
// the players' hashes, and reports a stream that stalls or a Redis that goes away without
// ever waiting on it. It sends nothing anywhere but its reads.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "kumite/game/session.h"

namespace kumite {

class StreamSink;  // game/stream_sink.h

/// Where and how a Redis spectator watches.
struct RedisSpectatorConfig {
  std::string url;          ///< redis://HOST[:PORT]/MATCH
  bool from_start = false;  ///< frame 0 instead of the latest snapshot
  int stall_ms = 3000;      ///< nothing new for this long: "stalled"
  int timeout_ms = 30000;   ///< nothing usable for this long: give up (0: never)
  /// Every stream entry read also goes here, in order (--record, --publish: re-publishing
  /// what this spectator watches); null: nowhere. Must outlive the session.
  StreamSink* copy = nullptr;
};

/// Figures of a Redis spectator's run, for the summary and --json.
struct RedisSpectatorSummary {
  bool started = false;   ///< the stream's header and a start state arrived
  bool complete = false;  ///< the match's end was received and reached
  bool agreed = false;    ///< the players agreed on the final state (from the stream's end)
  std::string end;        ///< the players' end ("match_over", ...), or "stream_lost", "refused", "quit"
  std::string reason;
  std::array<std::string, 2> names;
  std::uint32_t first_frame = 0;  ///< the frame watching started at
  double seconds = 0;             ///< from the start state to the end
  std::uint64_t entries = 0;      ///< stream entries read
  std::uint64_t refused = 0;      ///< entries that did not decode
  int hashes_checked = 0;
  int desyncs = 0;
  int stalls = 0;   ///< times the stream stalled
  int outages = 0;  ///< times Redis went away
};

/// One spectator of a match published to Redis.
class RedisSpectatorSession final : public Session {
 public:
  /// Starts reading for `model` (which must outlive the session). Throws
  /// std::invalid_argument for a malformed address.
  RedisSpectatorSession(const Model& model, const RedisSpectatorConfig& config);
  ~RedisSpectatorSession() override;

  void update(double wall_seconds) override;
  std::vector<SessionEvent> pollEvents() override;
  const Model& model() const override;
  const MatchState& current() const override;
  const MatchState& previous() const override;
  double blend() const override;
  /// 0: the camera follows the host's fighter.
  int localFighter() const override;
  std::array<FighterTasks, 2> tasks() const override;
  SessionStatus status() const override;
  /// A spectator gives no tasks (ignored).
  void setTask(int hand, const Task& task) override;
  /// Ignored.
  void setRail(double fraction) override;
  void setCrouch(double fraction) override;
  /// The host pauses the match; a spectator cannot (a message says so).
  void setPaused(bool paused) override;
  bool paused() const override;
  /// The host sets the game speed; a spectator cannot (a message says so).
  void setGameSpeed(double speed) override;
  double gameSpeed() const override;
  /// Not available (a message says so).
  void restart() override;

  /// True once the match was shown to its end, or watching cannot go on.
  bool finished() const;
  /// Stops watching now.
  void quit(const std::string& reason);
  /// The figures so far.
  RedisSpectatorSummary summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kumite
