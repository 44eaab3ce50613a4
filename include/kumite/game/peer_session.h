#pragma once
// The peer backend of Session: one fighter of a match between two programs, in deterministic
// lockstep over ENet (DESIGN.md, "Lockstep over ENet", "Planning under input delay"). Each
// peer plans only its own fighter and sends its action D frames ahead; a frame is stepped
// once both actions are known; periodic hash checks catch drift and the host's snapshot
// repairs it. The host is fighter 0 and owns game speed and pause; the joiner is fighter 1.
//
// Everything, the handshake included, happens in update(): it services the network without
// blocking, so a window can show "waiting for opponent…" from the start. Planning runs on its
// own thread.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kumite/game/session.h"
#include "kumite/sim/state_fields.h"

namespace kumite {

class StreamSink;  // game/stream_sink.h

/// How a peer is set up. The defaults suit a LAN and the internet with a forwarded UDP port.
struct PeerSessionConfig {
  bool host = true;                              ///< true: listen for a joiner; false: join `join_address`
  std::string bind_address = "0.0.0.0";          ///< host: local address to listen on
  std::uint16_t port = 7777;                     ///< host: UDP port to listen on (0: any free one; see listeningPort())
  std::string join_address;                      ///< joiner: the host's name or address
  std::uint16_t join_port = 7777;                ///< joiner: the host's port
  std::string name = "player";                   ///< shown to the other side (printable UTF-8, at most 32 bytes)
  int ai_level = 0;                              ///< 1-3: an AI commander gives this fighter's tasks; 0: the player does
  int generations = 0;                           ///< planner generations per frame (0: the AI level's, else the paper's)
  int threads = 0;                               ///< planner worker threads (0: hardware concurrency)
  std::uint64_t seed = 1;                        ///< host: the match seed (the joiner takes the host's)
  double start_distance = 0;                     ///< host: m between the fighters (0: the model's)
  double game_speed = 1.0;                       ///< host: fraction of real time, 0.12 to 1.0
  int input_delay = 0;                           ///< frames, 1-30 fixes it; 0 follows round trip, planning time and speed
  int hash_interval = 30;                        ///< host: frames between hash checks (30 = 1 s of game time)
  int timeout_ms = 5000;                         ///< a silent opponent is lost after this long
  std::uint32_t stop_frame = 0;                  ///< end the match after this frame (0: play until it is over)
  std::int64_t perturb_frame = -1;               ///< debug: add ε to one joint velocity right after this frame
  std::vector<FieldPerturbation> perturbations;  ///< debug: add EPS to FIELD right after FRAME, each (--debug-perturb)
  std::string dump_dir;        ///< on a desync, write the states of the desynced frame here as text (empty: nowhere)
  bool send_snapshots = true;  ///< host, debug: false leaves every desync uncorrected (kumite-desync --no-snapshots)
  std::string record_path;     ///< where the match record is saved at the end (empty: nowhere)
  std::string replay_folder;   ///< a window's replays folder: the record is kept there too (empty: not kept)
  // Reaching a peer behind a home router (net/rendezvous.h); all off unless asked for, as
  // everything here sends packets beyond this machine. `kumite host` turns the first two on.
  bool port_mapping = false;  ///< host: ask the router to forward `port` (UPnP IGD, then NAT-PMP)
  std::string stun_server;    ///< "HOST[:PORT]" asked for the public address (empty: none)
  std::string peer_code;      ///< host: a joiner's match code to punch a hole to; joiner: the host's, punched before connecting
  int punch_timeout_ms = 120000;  ///< hole punching gives up after this long, with a message
  /// Lines that come after the session's last event: the router mapping's removal when the
  /// session is destroyed. Empty: dropped.
  std::function<void(const std::string&)> late_log;
  double spectator_delay = 2.0;  ///< host: s between a frame being played and spectators seeing it (anti-ghosting)
  int max_spectators = 32;       ///< host: spectators served at once (0: none); more are refused
  /// Host: the delayed match stream (what spectators see, --spectator-delay behind) also goes
  /// here (kumite host --publish); null: nowhere. Must outlive the session.
  StreamSink* delayed_stream = nullptr;
};

/// One spectator as the host served it.
struct SpectatorServed {
  std::string name;
  std::string address;
  double seconds = 0;             ///< connected for
  double upload_bytes_per_s = 0;  ///< stream payload sent to it (ENet's headers not included)
  int snapshots = 0;              ///< snapshots sent to it (the first and one per resync)
  int ignored = 0;                ///< messages it sent that a spectator may not send
};

/// Figures of a networked run, for the summary line and --json.
struct PeerSummary {
  bool started = false;  ///< the handshake completed
  bool agreed = false;   ///< both peers confirmed the same final state
  std::string end;       ///< "match_over", "frame_limit", "quit", "peer_lost", "protocol_error", "refused", ...
  std::string reason;    ///< what ended it, for a person
  std::string opponent_name;
  std::string opponent_address;
  double seconds = 0;                         ///< wall time from the start of the match to its end
  std::uint64_t bytes_in = 0, bytes_out = 0;  ///< UDP bytes, ENet headers included
  double bytes_in_per_s = 0, bytes_out_per_s = 0;
  double rtt_mean_ms = 0, rtt_min_ms = 0, rtt_max_ms = 0, rtt_last_ms = 0;
  int rtt_samples = 0;
  int input_delay_initial = 0, input_delay_final = 0, input_delay_min = 0, input_delay_max = 0;
  int stalls = 0;       ///< waits for the opponent's action (counted once per wait)
  double stall_ms = 0;  ///< wall time spent in them
  int desyncs_detected = 0, desyncs_corrected = 0;
  int snapshots_sent = 0, snapshots_received = 0;
  double correction_ms_mean = 0, correction_ms_max = 0;  ///< detection to repair (host: to the matching hash)
  double correction_frames_mean = 0;                     ///< frames from the desynced frame to the repair
  int plans = 0, skips = 0;                              ///< frames planned, frames sent as the shifted previous plan
  double plan_ms_mean = 0;
  std::vector<std::string> desync_log;      ///< one line per desync: frame, fields that differed and by how much
  int spectators_served = 0;                ///< host: spectators welcomed
  int spectators_most = 0;                  ///< host: most at once
  int spectators_dropped = 0;               ///< host: dropped for falling behind
  int spectator_ignored = 0;                ///< host: messages spectators sent that they may not send
  int spectator_resyncs = 0;                ///< host: snapshots sent to spectators that reported drift
  std::vector<SpectatorServed> spectators;  ///< host: every spectator, with its figures
};

/// One player's side of a network match.
class PeerSession final : public Session {
 public:
  /// Where the session is.
  enum class Phase { Connecting, Playing, Ending, Ended };

  /// Starts listening (host) or connecting (joiner) for `model` (which must outlive the
  /// session). Throws net::NetError when the port cannot be bound or the host not resolved.
  PeerSession(const Model& model, const PeerSessionConfig& config);
  /// Leaves the match (a goodbye to the opponent) and saves the record if not done yet.
  ~PeerSession() override;

  void update(double wall_seconds) override;
  std::vector<SessionEvent> pollEvents() override;
  const Model& model() const override;
  const MatchState& current() const override;
  const MatchState& previous() const override;
  double blend() const override;
  int localFighter() const override;
  std::array<FighterTasks, 2> tasks() const override;
  SessionStatus status() const override;
  void setTask(int hand, const Task& task) override;
  void setRail(double fraction) override;
  void setCrouch(double fraction) override;
  /// Host: announces a pause (or resume) for a future frame. Joiner: refused with a message.
  void setPaused(bool paused) override;
  bool paused() const override;
  /// Host: announces a new game speed for a future frame. Joiner: refused with a message.
  void setGameSpeed(double speed) override;
  double gameSpeed() const override;
  /// Not available in network play (a message says so).
  void restart() override;

  /// Where the session is.
  Phase phase() const;
  /// True once the match has ended and the goodbye is done: the program may exit.
  bool finished() const { return phase() == Phase::Ended; }
  /// Leaves the match now (a goodbye with `reason`), saving the record.
  void quit(const std::string& reason);
  /// Host: the UDP port it listens on.
  std::uint16_t listeningPort() const;
  /// The figures so far (final once finished()).
  PeerSummary summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kumite
