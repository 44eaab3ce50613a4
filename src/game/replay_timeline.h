#pragma once
// A match record laid out for playback: where each frame's actions are, where playback can
// start (the keyframe snapshots), and the frames it spans. Built once per record; checks
// that the stream makes sense for this program (its model, frames in order, no gaps).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "game/record_file.h"
#include "kumite/sim/model.h"

namespace kumite {

/// The index of a record.
class ReplayTimeline {
 public:
  /// A place playback can start from.
  struct Keyframe {
    std::uint32_t frame = 0;  ///< the state's frame
    std::size_t entry = 0;    ///< index of its Snapshot entry (0: the header's initial state)
  };

  /// Indexes `record` for `model`. Throws RecordError when the record was made with another
  /// model, has no frames, or its frames are out of order or have a gap.
  ReplayTimeline(const Model& model, std::shared_ptr<const Record> record);

  /// The record.
  const Record& record() const { return *record_; }
  /// Its entries.
  const std::vector<StreamEntry>& entries() const { return record_->entries; }
  /// Its header.
  const StreamHeader& header() const { return record_->header(); }
  /// The first frame that can be shown (the first state).
  std::uint32_t firstFrame() const { return keyframes_.front().frame; }
  /// The last frame that can be shown (the state after the last recorded frame).
  std::uint32_t lastFrame() const { return last_frame_; }
  /// The End entry, if the record has one.
  const std::optional<StreamEnd>& end() const { return end_; }
  /// The keyframes, oldest first; the first is where the record starts.
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  /// The keyframe to start from to reach `frame` soonest (the newest at or before it).
  const Keyframe& keyframeFor(std::uint32_t frame) const;
  /// Whether the first keyframe is the header's initial state (version-1 records) rather
  /// than a snapshot.
  bool startsFromHeader() const { return keyframes_.front().entry == 0; }
  /// The frame the recording player played (0 or 1), or -1.
  int recorder() const { return record_->recorder <= 1 ? record_->recorder : -1; }

 private:
  std::shared_ptr<const Record> record_;
  std::vector<Keyframe> keyframes_;
  std::uint32_t last_frame_ = 0;
  std::optional<StreamEnd> end_;
};

}  // namespace kumite
