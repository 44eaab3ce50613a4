#pragma once
// Plays a match record from any frame: a seek starts a StreamFollower at the newest
// keyframe at or before the frame asked for and steps it there; playing on steps the same
// follower, fed the record's entries as it goes. So a seek lands on exactly the state that
// playing from the start would reach (the follower checks every hash and snapshot it passes),
// and costs at most one keyframe interval of steps.

#include <cstdint>
#include <memory>
#include <vector>

#include "game/replay_timeline.h"
#include "game/stream_follower.h"

namespace kumite {

/// A cursor over a record.
class ReplayPlayer {
 public:
  /// A player at the record's first frame. `model` and `timeline` must outlive it.
  ReplayPlayer(const Model& model, std::shared_ptr<const ReplayTimeline> timeline);
  ~ReplayPlayer();

  /// Moves to the state of `frame` (clamped to the record's frames). Events of the frames
  /// stepped to get there are dropped.
  void seek(std::uint32_t frame);
  /// Steps one frame; false at the record's last frame.
  bool step();

  /// The state shown.
  const MatchState& current() const { return follower_->current(); }
  /// The state one frame before (equal to current() right after a seek to a keyframe).
  const MatchState& previous() const { return follower_->previous(); }
  /// Both players' tasks in the frame that led to current().
  const std::array<FighterTasks, 2>& tasks() const { return follower_->tasks(); }
  /// The players' game speed at current().
  double recordedSpeed() const { return follower_->gameSpeed(); }
  /// True at the record's last frame.
  bool atEnd() const { return current().frame >= timeline_->lastFrame(); }
  /// Hits, desyncs found by the follower, ... since the last call.
  std::vector<SessionEvent> pollEvents() { return follower_->pollEvents(); }
  /// The index.
  const ReplayTimeline& timeline() const { return *timeline_; }

 private:
  void feed(std::uint32_t frame);

  const Model& model_;
  std::shared_ptr<const ReplayTimeline> timeline_;
  std::unique_ptr<StreamFollower> follower_;
  std::size_t next_entry_ = 0;
};

}  // namespace kumite
