#pragma once
// Builds the states of a match from its stream (match_stream.h), with a real World: the
// engine under a spectator's Session backend and the replay backend.
//
// Entries are pushed in stream order, from whatever carries them (an ENet channel, a Redis
// stream, a file); the caller steps the frames they make available at its own pace. The
// follower starts from the header's initial state (FollowFrom::Start) or from the first
// snapshot it gets (FollowFrom::Snapshot), then steps each frame's actions. Every Hash entry
// is checked against its own state at that frame: a mismatch is a desync event, and the next
// snapshot (which is also checked) repairs it. A gap in the frames (entries lost) also waits
// for the next snapshot. Nothing pushed can crash it or make it allocate without bound:
// entries that make no sense (another model, frames far ahead) are refused with a message.

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "game/match_stream.h"
#include "kumite/game/session.h"
#include "kumite/sim/world.h"

namespace kumite {

/// Where a follower starts.
enum class FollowFrom {
  Start,     ///< frame 0, from the header's seed and start distance
  Snapshot,  ///< the first snapshot pushed (joining late costs one snapshot)
};

/// Where a follower stands.
enum class FollowPhase {
  AwaitingHeader,    ///< nothing usable yet
  AwaitingSnapshot,  ///< has the header; waits for a snapshot (late join, or after a gap)
  Following,         ///< stepping frames
  Failed,            ///< the stream cannot be followed (error() says why)
};

/// "awaiting_header", "awaiting_snapshot", "following", "failed".
const char* followPhaseName(FollowPhase phase);

/// Turns match stream entries into states.
class StreamFollower {
 public:
  /// Most frames held that are not stepped yet (one hour at 30 Hz); more is refused.
  static constexpr std::size_t kMaxPendingFrames = 108'000;
  /// Own state hashes kept for checking Hash entries that arrive after the frame was stepped.
  static constexpr std::size_t kHashHistory = 1024;
  /// Snapshots of frames not reached yet that are kept (the oldest first), for repairs.
  static constexpr std::size_t kMaxSnapshotsAhead = 256;

  /// A follower for matches of `model` (which must outlive it).
  StreamFollower(const Model& model, FollowFrom from);
  ~StreamFollower();
  StreamFollower(const StreamFollower&) = delete;
  StreamFollower& operator=(const StreamFollower&) = delete;

  /// Takes the next entry of the stream. Entries that do not fit (a second header, a
  /// snapshot of another model, ...) become Message events; fatal ones move to Failed.
  void push(const StreamEntry& entry);
  /// Steps the next frame if its actions are here; false otherwise (or when over/failed).
  bool stepOne();
  /// Steps every frame available, at most `max_frames`; returns how many were stepped.
  std::size_t stepAvailable(std::size_t max_frames = SIZE_MAX);

  /// The phase.
  FollowPhase phase() const { return phase_; }
  /// Why the phase is Failed (empty otherwise).
  const std::string& error() const { return error_; }
  /// The header, once pushed.
  const std::optional<StreamHeader>& header() const { return header_; }
  /// The newest state stepped (the initial state until following).
  const MatchState& current() const { return cur_; }
  /// The state one frame before current() (equal to it right after a start or a repair).
  const MatchState& previous() const { return prev_; }
  /// Both players' tasks in the frame that led to current().
  const std::array<FighterTasks, 2>& tasks() const { return tasks_; }
  /// The game speed in force at current() (the host's announced changes applied).
  double gameSpeed() const { return speed_; }
  /// The pause in force at current().
  bool paused() const { return paused_; }
  /// The frame current() would reach by stepping everything pushed so far.
  std::uint32_t newestFrame() const;
  /// Frames pushed but not stepped yet.
  std::uint32_t framesBehind() const { return newestFrame() - cur_.frame; }
  /// The End entry, once pushed.
  const std::optional<StreamEnd>& end() const { return end_; }
  /// True once current() is the final state of the End entry (or the state says it is over
  /// and no frames follow).
  bool finished() const { return finished_; }
  /// Hash entries checked so far, and how many of them disagreed.
  int hashesChecked() const { return hashes_checked_; }
  /// Hash entries that disagreed with this follower's state.
  int desyncs() const { return desyncs_; }
  /// True between a detected desync and the snapshot that repairs it.
  bool desynced() const { return desynced_; }
  /// The events since the last call: hits, desync detected/corrected, match over, messages.
  std::vector<SessionEvent> pollEvents();

 private:
  void onHeader(const StreamHeader& h);
  void onSnapshot(const StreamSnapshot& s);
  void onFrames(const StreamFrames& f);
  void onHash(const StreamHash& h);
  void onEnd(const StreamEnd& e);
  void startAt(const MatchState& state);
  void applyControls();
  void checkHash(std::uint32_t frame, std::uint64_t theirs);
  void checkPendingSnapshot();
  void checkFinished();
  bool replaySince(const MatchState& state);
  void afterStep();
  void fail(const std::string& why);
  void message(std::uint32_t frame, const std::string& text);

  const Model& model_;
  FollowFrom from_;
  FollowPhase phase_ = FollowPhase::AwaitingHeader;
  std::string error_;
  std::unique_ptr<World> world_;
  std::optional<StreamHeader> header_;
  std::optional<StreamEnd> end_;
  MatchState cur_, prev_;
  std::array<FighterTasks, 2> tasks_{};
  double speed_ = 1.0;
  bool paused_ = false;
  bool finished_ = false;
  bool desynced_ = false;
  int hashes_checked_ = 0;
  int desyncs_ = 0;
  std::deque<StreamFrame> pending_;                      ///< frames pending_first_, pending_first_ + 1, ... not stepped
  std::uint32_t pending_first_ = 0;                      ///< == cur_.frame while following
  std::deque<StreamFrame> history_;                      ///< the last stepped frames, ending at cur_.frame - 1 (late repairs)
  std::map<std::uint32_t, std::uint64_t> hashes_;        ///< the stream's hashes not checked yet
  std::map<std::uint32_t, std::uint64_t> own_hashes_;    ///< own hashes of recent frames
  std::map<std::uint32_t, StreamControl> controls_;      ///< announced, not yet in force
  std::map<std::uint32_t, MatchState> snapshots_ahead_;  ///< snapshots of frames not reached yet
  std::vector<SessionEvent> events_;
};

}  // namespace kumite
