#pragma once
// The spectator backend of Session: watches a match another program hosts. The host sends a
// snapshot, then the match stream of confirmed frames (both fighters' actions, both players'
// tasks, the periodic hashes, speed and pause changes), each frame no sooner than its
// --spectator-delay after it was played. This session steps those frames at the game speed
// with a real World, checks the host's hashes (a mismatch asks the host for a new snapshot)
// and never sends anything that could change the match: only its acknowledgements.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "kumite/game/session.h"

namespace kumite {

class StreamSink;  // game/stream_sink.h

/// How a spectator connects.
struct SpectatorSessionConfig {
  std::string host_address;  ///< the host's name or address
  std::uint16_t host_port = 7777;
  std::string name = "spectator";  ///< shown in the host's log (printable UTF-8, at most 32 bytes)
  int timeout_ms = 5000;           ///< a silent host is lost after this long
  /// Every stream entry received also goes here, in order (--record, --publish: re-publishing
  /// what this spectator watches); null: nowhere. Must outlive the session.
  StreamSink* copy = nullptr;
};

/// Figures of a spectator's run, for the summary line and --json.
struct SpectatorSummary {
  bool started = false;   ///< the host welcomed this spectator
  bool complete = false;  ///< the match's end was received and reached
  bool agreed = false;    ///< the players agreed on the final state (from the stream's end)
  std::string end;        ///< "match_over", "frame_limit", ... as the players' (or "host_lost", "refused", ...)
  std::string reason;
  std::array<std::string, 2> names;
  double seconds = 0;                         ///< from the welcome to the end
  std::uint64_t bytes_in = 0, bytes_out = 0;  ///< UDP bytes, ENet headers included
  double bytes_in_per_s = 0, bytes_out_per_s = 0;
  std::uint32_t first_frame = 0;               ///< the frame this spectator started watching at
  int hashes_checked = 0;                      ///< host hashes compared with this spectator's state
  int desyncs = 0;                             ///< of them, the ones that differed
  int snapshots = 0;                           ///< snapshots received (the first and the repairs)
  double behind_s_mean = 0, behind_s_max = 0;  ///< how far behind live the shown frame was
};

/// One spectator of a network match.
class SpectatorSession final : public Session {
 public:
  /// Where the session is.
  enum class Phase { Connecting, Watching, Ended };

  /// Starts connecting to the host for `model` (which must outlive the session). Throws
  /// net::NetError when the host cannot be resolved.
  SpectatorSession(const Model& model, const SpectatorSessionConfig& config);
  /// Says goodbye to the host.
  ~SpectatorSession() override;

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

  /// Where the session is.
  Phase phase() const;
  /// True once the match is over and shown to its end, or the host is gone.
  bool finished() const { return phase() == Phase::Ended; }
  /// Leaves now.
  void quit(const std::string& reason);
  /// The figures so far.
  SpectatorSummary summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kumite
