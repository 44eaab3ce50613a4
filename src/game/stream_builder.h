#pragma once
// Turns a match as it is played (confirmed frames and their states) into match stream
// entries: the header and a snapshot first, frames batched, a Hash entry every
// hash_interval frames, a snapshot (and the Control in force) every few seconds so that a
// reader can start late and a replay can seek, the End last. The host's publisher, match
// records and tests all write their streams through it, so every stream has the same shape.

#include <array>
#include <cstdint>
#include <vector>

#include "game/match_stream.h"

namespace kumite {

/// How often a StreamBuilder cuts batches and takes snapshots.
struct StreamBuilderConfig {
  std::size_t batch_frames = 15;          ///< frames per Frames entry (0.5 s), 1..kMaxStreamBatch
  std::uint32_t snapshot_interval = 150;  ///< frames between snapshots (5 s), at least 1
};

/// Builds the entries of one match, in stream order.
class StreamBuilder {
 public:
  /// Starts the stream of a match of `model` (which must outlive the builder) at `start`
  /// (frame 0, or later for a stream started mid-match); queues the header, a snapshot of
  /// `start` and the Control in force. Throws std::invalid_argument on a bad config.
  StreamBuilder(const Model& model, const StreamHeader& header, const MatchState& start, StreamBuilderConfig config = {});

  /// Adds the confirmed frame that led from the previous state to `after`.
  void addFrame(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks, const MatchState& after);
  /// Adds the host's announced game speed / pause change.
  void addControl(const StreamControl& control);
  /// Adds a desync the players detected.
  void addDesync(const StreamDesync& desync);
  /// Ends the stream: the last batch, then `end`. Nothing may be added afterwards.
  void finish(const StreamEnd& end);
  /// The entries completed since the last call, in stream order.
  std::vector<StreamEntry> take();
  /// The frame of the newest state added.
  std::uint32_t frame() const { return frame_; }

 private:
  void flush();

  const Model& model_;
  StreamBuilderConfig config_;
  std::uint16_t hash_interval_;
  StreamControl control_;  ///< in force, repeated after each snapshot
  std::uint32_t frame_ = 0;
  bool finished_ = false;
  StreamFrames batch_;
  std::vector<StreamEntry> ready_;
};

/// A snapshot entry of `state`.
StreamSnapshot snapshotOf(const MatchState& state, const Model& model);

/// The End entry of a match that ended at `state` (scores and result from the state).
StreamEnd endOf(const MatchState& state, const Model& model, RecordEnd end, bool agreed, std::string reason);

}  // namespace kumite
