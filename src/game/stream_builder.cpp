#include "game/stream_builder.h"

#include <stdexcept>
#include <utility>

namespace kumite {

StreamBuilder::StreamBuilder(const Model& model, const StreamHeader& header, const MatchState& start, StreamBuilderConfig config)
    : model_(model), config_(config), hash_interval_(header.hash_interval), frame_(start.frame) {
  if (config.batch_frames < 1 || config.batch_frames > kMaxStreamBatch)
    throw std::invalid_argument("stream batch_frames must be 1.." + std::to_string(kMaxStreamBatch));
  if (config.snapshot_interval < 1) throw std::invalid_argument("stream snapshot_interval must be at least 1");
  if (hash_interval_ < 1) throw std::invalid_argument("stream hash_interval must be at least 1");
  control_ = {start.frame, header.game_speed, header.paused};
  ready_.emplace_back(header);
  ready_.emplace_back(snapshotOf(start, model_));
  ready_.emplace_back(control_);
  batch_.first_frame = frame_;
}

void StreamBuilder::addFrame(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks,
                             const MatchState& after) {
  if (finished_) throw std::logic_error("StreamBuilder::addFrame after finish");
  if (after.frame != frame_ + 1)
    throw std::invalid_argument("StreamBuilder::addFrame: state of frame " + std::to_string(after.frame) + " after frame " +
                                std::to_string(frame_));
  if (batch_.frames.empty()) batch_.first_frame = frame_;
  batch_.frames.push_back({actions, tasks});
  frame_ = after.frame;
  const bool hash_due = frame_ % hash_interval_ == 0;
  const bool snapshot_due = frame_ % config_.snapshot_interval == 0;
  if (hash_due || snapshot_due || batch_.frames.size() >= config_.batch_frames) flush();
  if (hash_due) ready_.emplace_back(StreamHash{frame_, after.hash(model_)});
  if (snapshot_due) {
    ready_.emplace_back(snapshotOf(after, model_));
    // A reader starting at this snapshot never saw the Control entries before it.
    ready_.emplace_back(StreamControl{frame_, control_.game_speed, control_.paused});
  }
}

void StreamBuilder::addControl(const StreamControl& control) {
  flush();  // frames before the change first, so entries stay in frame order
  control_ = control;
  ready_.emplace_back(control);
}

void StreamBuilder::addDesync(const StreamDesync& desync) {
  flush();
  ready_.emplace_back(desync);
}

void StreamBuilder::finish(const StreamEnd& end) {
  if (finished_) return;
  flush();
  ready_.emplace_back(end);
  finished_ = true;
}

std::vector<StreamEntry> StreamBuilder::take() { return std::exchange(ready_, {}); }

void StreamBuilder::flush() {
  if (batch_.frames.empty()) return;
  ready_.emplace_back(std::move(batch_));
  batch_ = StreamFrames{};
  batch_.first_frame = frame_;
}

StreamSnapshot snapshotOf(const MatchState& state, const Model& model) { return {state.frame, state.toBytes(model)}; }

StreamEnd endOf(const MatchState& state, const Model& model, RecordEnd end, bool agreed, std::string reason) {
  StreamEnd e;
  e.final_frame = state.frame;
  e.final_hash = state.hash(model);
  e.score = {state.fighters[0].score, state.fighters[1].score};
  e.result = state.result;
  e.end = end;
  e.agreed = agreed;
  e.reason = std::move(reason);
  return e;
}

}  // namespace kumite
