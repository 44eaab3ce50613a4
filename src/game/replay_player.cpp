#include "game/replay_player.h"

#include <algorithm>

namespace kumite {

ReplayPlayer::ReplayPlayer(const Model& model, std::shared_ptr<const ReplayTimeline> timeline)
    : model_(model), timeline_(std::move(timeline)) {
  seek(timeline_->firstFrame());
}

ReplayPlayer::~ReplayPlayer() = default;

// Pushes entries until the follower holds the actions that lead to `frame` (and whatever
// hashes and snapshots come with them).
void ReplayPlayer::feed(std::uint32_t frame) {
  const auto& entries = timeline_->entries();
  while (next_entry_ < entries.size() && (follower_->newestFrame() < frame || follower_->phase() != FollowPhase::Following)) {
    follower_->push(entries[next_entry_++]);
  }
  // Entries that belong to the frame reached (its hash, a snapshot, the end) go in too.
  while (next_entry_ < entries.size() && !std::holds_alternative<StreamFrames>(entries[next_entry_]))
    follower_->push(entries[next_entry_++]);
}

void ReplayPlayer::seek(std::uint32_t frame) {
  frame = std::clamp(frame, timeline_->firstFrame(), timeline_->lastFrame());
  const ReplayTimeline::Keyframe& key = timeline_->keyframeFor(frame);
  const bool from_header = key.entry == 0;
  follower_ = std::make_unique<StreamFollower>(model_, from_header ? FollowFrom::Start : FollowFrom::Snapshot);
  follower_->push(timeline_->entries().front());
  next_entry_ = from_header ? 1 : key.entry;
  feed(frame);
  while (current().frame < frame && follower_->stepOne()) feed(current().frame + 1);
  follower_->pollEvents();
}

bool ReplayPlayer::step() {
  if (atEnd()) return false;
  feed(current().frame + 1);
  return follower_->stepOne();
}

}  // namespace kumite
