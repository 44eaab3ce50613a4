#pragma once
// A match as it is played, kept as its record (record_file.h). Any backend feeds it as a
// FrameObserver; the entries are cut by StreamBuilder (the one rule for the stream's shape:
// header, snapshot, batches, hashes, keyframe snapshots every few seconds, end); a spectator
// that already has the entries appends them with add(). Everything stays in memory until
// save(); record() includes the frames of the batch not yet closed, so an instant replay sees
// the newest frame.

#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "game/record_file.h"
#include "game/stream_builder.h"
#include "kumite/game/frame_observer.h"
#include "kumite/sim/model.h"

namespace kumite {

/// What the record says about the match besides its frames.
struct RecorderSetup {
  std::array<std::string, 2> names{"fighter 1", "fighter 2"};  ///< [0] the host's (or first) fighter
  std::uint64_t seed = 0;
  double start_distance = 0;                 ///< m (0: the model's)
  std::uint8_t recorder = kRecordNoFighter;  ///< the fighter the recording player plays
  std::uint16_t hash_interval = 30;          ///< frames between Hash entries
  std::uint8_t input_delay = 0;
  StreamBuilderConfig cut{30, kRecordKeyframeInterval};  ///< 1 s batches, a keyframe snapshot every 3 s
};

/// Builds a record frame by frame.
class MatchRecorder final : public FrameObserver {
 public:
  /// A recorder for matches of `model` (which must outlive it).
  MatchRecorder(const Model& model, RecorderSetup setup);
  ~MatchRecorder() override;

  void started(const MatchState& state, double game_speed, bool paused) override;
  void stepped(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks, const MatchState& after) override;
  void control(std::uint32_t frame, double game_speed, bool paused) override;

  /// A desync the players found at `frame`.
  void desync(std::uint32_t frame, const std::string& text);
  /// Ends the record at the last state stepped; later frames are ignored until started().
  void finish(RecordEnd end, bool agreed, const std::string& reason);
  /// Appends an entry received from elsewhere (a spectator's stream); a Header restarts the
  /// record. Entries before the first Header or after the End are dropped.
  void add(const StreamEntry& entry);

  /// True once started() (or a Header) was given.
  bool hasMatch() const { return !entries_.empty() || !tail_.empty(); }
  /// Frames stepped in the current match.
  std::uint32_t framesStepped() const { return frames_; }
  /// True once finish() was called (or an End added) for the current match.
  bool finished() const { return finished_; }
  /// The state after the last frame (the start state before any).
  const MatchState& last() const { return last_; }
  /// The record so far.
  Record record() const;
  /// Saves record() to `path` (temporary file and rename); throws std::runtime_error.
  void save(const std::filesystem::path& path) const;

 private:
  void take();

  const Model& model_;
  RecorderSetup setup_;
  std::unique_ptr<StreamBuilder> builder_;
  std::vector<StreamEntry> entries_;
  std::deque<StreamFrame> tail_;  ///< frames the builder has not put in an entry yet
  std::uint32_t tail_first_ = 0;  ///< frame of tail_.front()
  MatchState last_;
  std::uint32_t frames_ = 0;
  bool finished_ = false;
};

}  // namespace kumite
