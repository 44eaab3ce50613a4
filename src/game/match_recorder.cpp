#include "game/match_recorder.h"

#include <algorithm>

#include "net/wire.h"

namespace kumite {

MatchRecorder::MatchRecorder(const Model& model, RecorderSetup setup) : model_(model), setup_(std::move(setup)) {
  setup_.hash_interval = std::max<std::uint16_t>(1, setup_.hash_interval);
  // The stream carries printable names of at most 32 bytes.
  for (std::size_t i = 0; i < 2; ++i)
    if (!net::textProblem(setup_.names[i], kMaxStreamNameBytes).empty() || setup_.names[i].empty())
      setup_.names[i] = "fighter " + std::to_string(i + 1);
}

MatchRecorder::~MatchRecorder() = default;

void MatchRecorder::started(const MatchState& state, double game_speed, bool paused) {
  entries_.clear();
  tail_.clear();
  tail_first_ = state.frame;
  frames_ = 0;
  finished_ = false;
  last_ = state;
  StreamHeader h;
  h.program_version = programVersion();
  h.model_hash = model_.hash();
  h.seed = setup_.seed;
  h.start_distance = setup_.start_distance;
  h.names = setup_.names;
  h.hash_interval = setup_.hash_interval;
  h.input_delay = std::min<std::uint8_t>(setup_.input_delay, 30);
  // The stream carries the players' game speed, 0.12x to 1x.
  h.game_speed = static_cast<float>(std::clamp(game_speed, 0.12, 1.0));
  h.paused = paused;
  builder_ = std::make_unique<StreamBuilder>(model_, h, state, setup_.cut);
  take();
}

void MatchRecorder::take() {
  for (StreamEntry& e : builder_->take()) {
    if (const auto* f = std::get_if<StreamFrames>(&e))
      while (!tail_.empty() && tail_first_ < f->endFrame()) {
        tail_.pop_front();
        ++tail_first_;
      }
    entries_.push_back(std::move(e));
  }
}

void MatchRecorder::stepped(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks,
                            const MatchState& after) {
  if (!builder_ || finished_) return;
  if (tail_.empty()) tail_first_ = last_.frame;
  tail_.push_back({actions, tasks});
  builder_->addFrame(actions, tasks, after);
  last_ = after;
  ++frames_;
  take();
}

void MatchRecorder::control(std::uint32_t frame, double game_speed, bool paused) {
  if (!builder_ || finished_) return;
  builder_->addControl({frame, static_cast<float>(std::clamp(game_speed, 0.12, 1.0)), paused});
  take();
}

void MatchRecorder::desync(std::uint32_t frame, const std::string& text) {
  if (!builder_ || finished_) return;
  builder_->addDesync({frame, text.substr(0, kMaxStreamTextBytes)});
  take();
}

void MatchRecorder::finish(RecordEnd end, bool agreed, const std::string& reason) {
  if (!builder_ || finished_) return;
  builder_->finish(endOf(last_, model_, end, agreed, reason.substr(0, kMaxStreamTextBytes)));
  take();
  finished_ = true;
}

void MatchRecorder::add(const StreamEntry& entry) {
  if (std::holds_alternative<StreamHeader>(entry)) {
    builder_.reset();
    entries_.clear();
    tail_.clear();
    frames_ = 0;
    finished_ = false;
  } else if (entries_.empty() || finished_ || builder_) {
    return;  // nothing before a header, after the end, or into a match this recorder steps itself
  }
  if (const auto* f = std::get_if<StreamFrames>(&entry)) frames_ += static_cast<std::uint32_t>(f->frames.size());
  if (std::holds_alternative<StreamEnd>(entry)) finished_ = true;
  entries_.push_back(entry);
}

Record MatchRecorder::record() const {
  Record r;
  r.program_version = programVersion();
  r.model_hash = model_.hash();
  r.recorder = setup_.recorder;
  r.entries = entries_;
  if (!tail_.empty()) {
    StreamFrames open;
    open.first_frame = tail_first_;
    open.frames.assign(tail_.begin(), tail_.end());
    r.entries.emplace_back(std::move(open));
  }
  return r;
}

void MatchRecorder::save(const std::filesystem::path& path) const { saveRecord(path, record()); }

}  // namespace kumite
