#include "game/replay_timeline.h"

#include <algorithm>

namespace kumite {

ReplayTimeline::ReplayTimeline(const Model& model, std::shared_ptr<const Record> record) : record_(std::move(record)) {
  const StreamHeader& h = record_->header();
  if (h.model_hash != model.hash()) throw RecordError(modelMismatch(model, *record_, h.model_hash));
  std::optional<std::uint32_t> next;  // the frame the next Frames entry must start at
  for (std::size_t i = 1; i < record_->entries.size(); ++i) {
    const StreamEntry& e = record_->entries[i];
    if (const auto* s = std::get_if<StreamSnapshot>(&e)) {
      if (next && s->frame != *next)
        throw RecordError("the snapshot at frame " + std::to_string(s->frame) + " does not follow frame " +
                          std::to_string(*next));
      if (!next) next = s->frame;
      keyframes_.push_back({s->frame, i});
    } else if (const auto* f = std::get_if<StreamFrames>(&e)) {
      if (!next) {
        if (f->first_frame != 0)
          throw RecordError("the record's frames start at frame " + std::to_string(f->first_frame) + " without a snapshot");
        next = 0;
        keyframes_.push_back({0, 0});  // version 1: from the header's seed and distance
      }
      if (f->first_frame != *next)
        throw RecordError("the record's frames jump from frame " + std::to_string(*next) + " to frame " +
                          std::to_string(f->first_frame));
      next = f->endFrame();
    } else if (const auto* end = std::get_if<StreamEnd>(&e)) {
      end_ = *end;
    }
  }
  if (keyframes_.empty()) throw RecordError("the record holds no frames");
  last_frame_ = next.value_or(keyframes_.front().frame);
}

const ReplayTimeline::Keyframe& ReplayTimeline::keyframeFor(std::uint32_t frame) const {
  const auto it = std::upper_bound(keyframes_.begin(), keyframes_.end(), frame,
                                   [](std::uint32_t f, const Keyframe& k) { return f < k.frame; });
  return it == keyframes_.begin() ? keyframes_.front() : *std::prev(it);
}

}  // namespace kumite
