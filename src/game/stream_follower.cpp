#include "game/stream_follower.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "kumite/sim/hash.h"

namespace kumite {
namespace {

std::string joinDifferences(const MatchState& a, const MatchState& b) {
  std::string out;
  for (const std::string& d : describeDifferences(a, b)) out += (out.empty() ? "" : "; ") + d;
  return out.empty() ? "no field differs" : out;
}

// The headless final line's fields, for the match-over event.
std::string finalLine(const MatchState& s, const Model& m) {
  return "frame=" + std::to_string(s.frame) + " hash=" + hashHex(s.hash(m)) + " score=" + std::to_string(s.fighters[0].score) +
         ":" + std::to_string(s.fighters[1].score);
}

}  // namespace

const char* followPhaseName(FollowPhase phase) {
  switch (phase) {
    case FollowPhase::AwaitingHeader: return "awaiting_header";
    case FollowPhase::AwaitingSnapshot: return "awaiting_snapshot";
    case FollowPhase::Following: return "following";
    case FollowPhase::Failed: return "failed";
  }
  return "?";
}

StreamFollower::StreamFollower(const Model& model, FollowFrom from)
    : model_(model), from_(from), world_(std::make_unique<World>(model)), cur_(initialState(model)), prev_(cur_) {}

StreamFollower::~StreamFollower() = default;

void StreamFollower::push(const StreamEntry& entry) {
  if (phase_ == FollowPhase::Failed) return;
  std::visit(
      [this](const auto& e) {
        using T = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<T, StreamHeader>)
          onHeader(e);
        else if constexpr (std::is_same_v<T, StreamSnapshot>)
          onSnapshot(e);
        else if constexpr (std::is_same_v<T, StreamFrames>)
          onFrames(e);
        else if constexpr (std::is_same_v<T, StreamHash>)
          onHash(e);
        else if constexpr (std::is_same_v<T, StreamEnd>)
          onEnd(e);
        else if constexpr (std::is_same_v<T, StreamControl>) {
          controls_[e.frame] = e;
          if (phase_ == FollowPhase::Following) applyControls();
        } else if constexpr (std::is_same_v<T, StreamDesync>) {
          message(e.frame, "the players resynchronised at frame " + std::to_string(e.frame) + ": " + e.text);
        }
      },
      entry);
}

void StreamFollower::onHeader(const StreamHeader& h) {
  if (header_) {
    if (!(h == *header_)) message(0, "a second, different stream header was ignored");
    return;
  }
  if (h.model_hash != model_.hash()) {
    fail("the stream's model (hash " + hashHex(h.model_hash) + ") is not this program's (" + hashHex(model_.hash()) +
         "): use the players' data folder (--data)");
    return;
  }
  header_ = h;
  speed_ = h.game_speed;
  paused_ = h.paused;
  phase_ = FollowPhase::AwaitingSnapshot;
  if (from_ == FollowFrom::Start) startAt(initialState(model_, h.start_distance));
}

void StreamFollower::onSnapshot(const StreamSnapshot& s) {
  if (!header_) {
    message(s.frame, "a snapshot before the stream header was ignored");
    return;
  }
  MatchState state;
  try {
    state = MatchState::fromBytes(s.state, model_);
  } catch (const DecodeError& e) {
    message(s.frame, std::string("the snapshot at frame ") + std::to_string(s.frame) + " was refused: " + e.what());
    return;
  }
  if (state.frame != s.frame) {
    message(s.frame,
            "the snapshot at frame " + std::to_string(s.frame) + " holds frame " + std::to_string(state.frame) + ": refused");
    return;
  }
  if (phase_ != FollowPhase::Following) {
    const bool repair = desynced_;
    startAt(state);
    if (repair) {
      desynced_ = false;
      events_.push_back(
          {SessionEvent::Kind::DesyncCorrected, {}, s.frame, "restarted from the snapshot at frame " + std::to_string(s.frame)});
    }
    return;
  }
  if (s.frame >= cur_.frame) {
    if (snapshots_ahead_.size() < kMaxSnapshotsAhead) snapshots_ahead_.insert_or_assign(s.frame, std::move(state));
    checkPendingSnapshot();
    return;
  }
  // Behind us: check it against the hash we had then; repair by replaying what came since.
  const auto own = own_hashes_.find(s.frame);
  if (own != own_hashes_.end() && own->second == state.hash(model_) && !desynced_) return;
  if (!replaySince(state))
    message(s.frame, "the snapshot at frame " + std::to_string(s.frame) + " is too old to repair from: ignored");
}

bool StreamFollower::replaySince(const MatchState& state) {
  const std::uint32_t history_first = cur_.frame - static_cast<std::uint32_t>(history_.size());
  if (state.frame < history_first || state.frame >= cur_.frame) return false;
  const MatchState before = cur_;
  world_->load(state);
  MatchState p = state;
  for (std::size_t k = state.frame - history_first; k < history_.size(); ++k) {
    p = world_->save();
    world_->step(history_[k].actions[0], history_[k].actions[1]);
  }
  MatchState repaired = world_->save();
  if (repaired == before) return true;
  if (!desynced_) {
    ++desyncs_;
    events_.push_back(
        {SessionEvent::Kind::DesyncDetected,
         {},
         state.frame,
         "the snapshot at frame " + std::to_string(state.frame) + " differs: " + joinDifferences(before, repaired)});
  }
  desynced_ = false;
  prev_ = std::move(p);
  cur_ = std::move(repaired);
  own_hashes_.clear();
  own_hashes_[cur_.frame] = cur_.hash(model_);
  events_.push_back({SessionEvent::Kind::DesyncCorrected,
                     {},
                     cur_.frame,
                     "repaired from the snapshot at frame " + std::to_string(state.frame)});
  return true;
}

void StreamFollower::onFrames(const StreamFrames& f) {
  if (!header_) {
    message(f.first_frame, "frames before the stream header were ignored");
    return;
  }
  const std::uint32_t next = pending_first_ + static_cast<std::uint32_t>(pending_.size());
  const bool waiting = phase_ != FollowPhase::Following;
  if (pending_.empty() && waiting) {
    pending_first_ = f.first_frame;
  } else if (f.first_frame > next) {
    if (!waiting) {
      message(next, "frames " + std::to_string(next) + " to " + std::to_string(f.first_frame - 1) +
                        " are missing from the stream: waiting for the next snapshot");
      phase_ = FollowPhase::AwaitingSnapshot;
      history_.clear();
    }
    pending_.clear();
    pending_first_ = f.first_frame;
  }
  const std::uint32_t have = pending_first_ + static_cast<std::uint32_t>(pending_.size());
  for (std::size_t k = 0; k < f.frames.size(); ++k) {
    if (f.first_frame + k < have) continue;  // already here (an overlapping batch)
    pending_.push_back(f.frames[k]);
  }
  if (pending_.size() > kMaxPendingFrames) {
    if (waiting) {
      // Nothing can be stepped before a snapshot: keep the newest frames only.
      const std::size_t drop = pending_.size() - kMaxPendingFrames;
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(drop));
      pending_first_ += static_cast<std::uint32_t>(drop);
    } else {
      fail("more than " + std::to_string(kMaxPendingFrames) + " frames are waiting to be stepped");
    }
  }
}

void StreamFollower::onHash(const StreamHash& h) {
  if (phase_ == FollowPhase::Following && h.frame <= cur_.frame) {
    if (own_hashes_.contains(h.frame)) checkHash(h.frame, h.hash);
    return;
  }
  hashes_[h.frame] = h.hash;
  // Keep the table bounded whatever the stream sends: a hash far ahead is useless anyway.
  while (hashes_.size() > kHashHistory) hashes_.erase(std::prev(hashes_.end()));
}

void StreamFollower::onEnd(const StreamEnd& e) {
  end_ = e;
  checkFinished();
}

void StreamFollower::startAt(const MatchState& state) {
  world_->load(state);
  cur_ = prev_ = state;
  while (!pending_.empty() && pending_first_ < state.frame) {
    pending_.pop_front();
    ++pending_first_;
  }
  if (pending_.empty() || pending_first_ != state.frame) {
    pending_.clear();
    pending_first_ = state.frame;
  }
  history_.clear();
  own_hashes_.clear();
  snapshots_ahead_.clear();
  phase_ = FollowPhase::Following;
  afterStep();
}

bool StreamFollower::stepOne() {
  if (phase_ != FollowPhase::Following || finished_ || pending_.empty()) return false;
  const StreamFrame frame = pending_.front();
  pending_.pop_front();
  ++pending_first_;
  MatchState before = cur_;
  const FrameEvents ev = world_->step(frame.actions[0], frame.actions[1]);
  if (!ev.stepped) {
    message(cur_.frame, "frames after the end of the match were ignored");
    pending_.clear();
    pending_first_ = cur_.frame;
    return false;
  }
  prev_ = std::move(before);
  cur_ = world_->save();
  tasks_ = frame.tasks;
  history_.push_back(frame);
  if (history_.size() > kHashHistory) history_.pop_front();
  for (const Hit& h : ev.hits) events_.push_back(SessionEvent::ofHit(h));
  afterStep();
  return true;
}

std::size_t StreamFollower::stepAvailable(std::size_t max_frames) {
  std::size_t n = 0;
  while (n < max_frames && stepOne()) ++n;
  return n;
}

void StreamFollower::afterStep() {
  own_hashes_[cur_.frame] = cur_.hash(model_);
  while (own_hashes_.size() > kHashHistory) own_hashes_.erase(own_hashes_.begin());
  applyControls();
  while (!hashes_.empty() && hashes_.begin()->first <= cur_.frame) {
    const auto [frame, hash] = *hashes_.begin();
    hashes_.erase(hashes_.begin());
    if (own_hashes_.contains(frame)) checkHash(frame, hash);
  }
  checkPendingSnapshot();
  checkFinished();
}

void StreamFollower::applyControls() {
  while (!controls_.empty() && controls_.begin()->first <= cur_.frame) {
    speed_ = controls_.begin()->second.game_speed;
    paused_ = controls_.begin()->second.paused;
    controls_.erase(controls_.begin());
  }
}

void StreamFollower::checkHash(std::uint32_t frame, std::uint64_t theirs) {
  ++hashes_checked_;
  const std::uint64_t ours = own_hashes_.at(frame);
  if (ours == theirs) return;
  ++desyncs_;
  if (desynced_) return;  // reported once until the next snapshot repairs it
  desynced_ = true;
  events_.push_back({SessionEvent::Kind::DesyncDetected,
                     {},
                     frame,
                     "desync at frame " + std::to_string(frame) + ": the stream's hash is " + hashHex(theirs) +
                         ", this state's " + hashHex(ours)});
}

void StreamFollower::checkPendingSnapshot() {
  while (!snapshots_ahead_.empty() && snapshots_ahead_.begin()->first < cur_.frame)
    snapshots_ahead_.erase(snapshots_ahead_.begin());
  if (snapshots_ahead_.empty() || snapshots_ahead_.begin()->first != cur_.frame) return;
  MatchState snap = std::move(snapshots_ahead_.begin()->second);
  snapshots_ahead_.erase(snapshots_ahead_.begin());
  if (snap == cur_) {
    if (desynced_) {
      desynced_ = false;  // a later state agrees again: nothing to repair
      events_.push_back({SessionEvent::Kind::DesyncCorrected,
                         {},
                         cur_.frame,
                         "the snapshot at frame " + std::to_string(cur_.frame) + " agrees"});
    }
    return;
  }
  if (!desynced_) {
    ++desyncs_;
    events_.push_back({SessionEvent::Kind::DesyncDetected,
                       {},
                       cur_.frame,
                       "the snapshot at frame " + std::to_string(cur_.frame) + " differs: " + joinDifferences(cur_, snap)});
  }
  desynced_ = false;
  world_->load(snap);
  cur_ = snap;
  own_hashes_[cur_.frame] = cur_.hash(model_);
  events_.push_back({SessionEvent::Kind::DesyncCorrected,
                     {},
                     cur_.frame,
                     "state replaced by the snapshot at frame " + std::to_string(cur_.frame)});
}

void StreamFollower::checkFinished() {
  if (finished_ || !end_ || phase_ != FollowPhase::Following || cur_.frame < end_->final_frame) return;
  finished_ = true;
  const std::uint64_t ours = cur_.hash(model_);
  if (cur_.frame != end_->final_frame || ours != end_->final_hash) {
    ++desyncs_;
    events_.push_back({SessionEvent::Kind::DesyncDetected,
                       {},
                       cur_.frame,
                       "the final state differs from the players': theirs frame=" + std::to_string(end_->final_frame) +
                           " hash=" + hashHex(end_->final_hash) + ", this one " + finalLine(cur_, model_)});
  }
  events_.push_back({SessionEvent::Kind::MatchOver, {}, cur_.frame, finalLine(cur_, model_)});
}

std::uint32_t StreamFollower::newestFrame() const {
  if (phase_ != FollowPhase::Following) return cur_.frame;
  return pending_first_ + static_cast<std::uint32_t>(pending_.size());
}

std::vector<SessionEvent> StreamFollower::pollEvents() { return std::exchange(events_, {}); }

void StreamFollower::fail(const std::string& why) {
  phase_ = FollowPhase::Failed;
  error_ = why;
  events_.push_back({SessionEvent::Kind::Message, {}, cur_.frame, why});
}

void StreamFollower::message(std::uint32_t frame, const std::string& text) {
  events_.push_back({SessionEvent::Kind::Message, {}, frame, text});
}

}  // namespace kumite
