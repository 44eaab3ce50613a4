#include "net/lockstep.h"

#include <algorithm>
#include <cmath>

namespace kumite::net {

ActionStream::ActionStream(const Prefill& prefill) : actions_(prefill.frames, prefill.action), huds_(prefill.frames) {}

ActionStream::Added ActionStream::add(const FrameAction& frame) {
  if (frame.frame < next()) return actions_[frame.frame] == frame.action ? Added::Duplicate : Added::Conflict;
  if (frame.frame > next()) return Added::Gap;
  actions_.push_back(frame.action);
  huds_.push_back(frame.hud);
  newest_ = frame;
  return Added::New;
}

ActionStream::View ActionStream::view(std::uint32_t from) const {
  View v;
  v.first = from;
  if (from < next()) v.known.assign(actions_.begin() + from, actions_.end());
  v.newest = newest_;
  v.held = actions_.empty() ? Action{} : actions_.back();
  return v;
}

Action ActionStream::View::guess(std::uint32_t frame) const {
  if (frame >= first && frame - first < known.size()) return known[frame - first];
  if (!newest || frame <= newest->frame) return held;
  const auto& p = newest->predicted;
  if (p.empty()) return newest->action;
  return p[std::min<std::size_t>(frame - newest->frame - 1, p.size() - 1)];
}

void OutQueue::push(FrameAction frame) { pending_.push_back(std::move(frame)); }

void OutQueue::ack(std::uint32_t frame) {
  while (!pending_.empty() && pending_.front().frame <= frame) pending_.pop_front();
  acked_next_ = std::max(acked_next_, frame + 1);
}

std::size_t actionsBytes(std::size_t frames, std::size_t predicted) {
  // type + count, then per frame: frame u32, action, predicted count u8, the HUD bytes.
  constexpr std::size_t action = kActionBytes;
  return 2 + frames * (4 + action + 1 + kHudBytes) + predicted * action;
}

std::optional<Actions> OutQueue::packet(std::size_t max_bytes) const {
  if (pending_.empty()) return std::nullopt;
  std::size_t n = std::min(pending_.size(), kMaxBatch);
  while (n > 1 && actionsBytes(n, 0) > max_bytes) --n;
  Actions a;
  a.frames.assign(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
  for (auto& f : a.frames) f.predicted.clear();
  // Only the newest queued frame's predictions matter to the opponent, and only if they fit.
  if (n == pending_.size() && actionsBytes(n, pending_.back().predicted.size()) <= max_bytes)
    a.frames.back().predicted = pending_.back().predicted;
  return a;
}

void RttEstimator::add(double sample_ms, double arrival_ms) {
  if (!std::isfinite(sample_ms) || sample_ms < 0 || !std::isfinite(arrival_ms)) return;
  const double sent_ms = arrival_ms - sample_ms;
  const bool echo =
      last_arrival_ms_ && sent_ms > *last_sent_ms_ && arrival_ms - *last_arrival_ms_ < 0.5 * (sent_ms - *last_sent_ms_);
  last_arrival_ms_ = arrival_ms;
  last_sent_ms_ = sent_ms;
  max_ = std::max(max_, sample_ms);
  if (echo && count_ > 0) {
    ++stale_;
    return;
  }
  // A sample far above the estimate waits for the next one: a lasting change of the path
  // confirms it (both are taken), the first sample after a stall does not (it is left out).
  if (pending_ms_) {
    const double held = *pending_ms_;
    pending_ms_.reset();
    if (sample_ms >= 0.5 * held)
      add(held);
    else
      ++stale_;
  } else if (count_ >= 4 && sample_ms > smoothed_ + 4 * std::max(deviation_, 1.0) && sample_ms > 2 * smoothed_) {
    pending_ms_ = sample_ms;
    return;
  }
  add(sample_ms);
}

void RttEstimator::add(double sample_ms) {
  if (!std::isfinite(sample_ms) || sample_ms < 0) return;
  if (count_ == 0) {
    smoothed_ = sample_ms;
    deviation_ = sample_ms / 2;
    min_ = max_ = sample_ms;
  } else {
    deviation_ += (std::abs(sample_ms - smoothed_) - deviation_) / 4;
    smoothed_ += (sample_ms - smoothed_) / 8;
    min_ = std::min(min_, sample_ms);
    max_ = std::max(max_, sample_ms);
  }
  sum_ += sample_ms;
  ++count_;
}

int neededDelay(const DelayNeeds& n) {
  const double frame_ms = std::max(1.0, n.frame_ms);
  const double cover = std::max(0.0, n.rtt_ms) + 2 * std::max(0.0, n.rtt_dev_ms) + std::max(0.0, n.plan_ms);
  const double frames = std::ceil(cover / frame_ms - 1e-9) + 1;
  return static_cast<int>(std::clamp(frames, 1.0, static_cast<double>(kMaxInputDelay)));
}

InputDelay::InputDelay(int initial, bool fixed, double fall_after_s)
    : frames_(std::clamp(initial, 1, static_cast<int>(kMaxInputDelay))),
      min_(frames_),
      max_(frames_),
      fixed_(fixed),
      fall_after_s_(fall_after_s) {}

void InputDelay::update(int needed, double now_s) {
  if (fixed_) return;
  needed = std::clamp(needed, 1, static_cast<int>(kMaxInputDelay));
  if (needed > frames_) {
    ++frames_;
    lower_since_.reset();
  } else if (needed < frames_) {
    if (!lower_since_) {
      lower_since_ = now_s;
      lower_peak_ = needed;
    }
    lower_peak_ = std::max(lower_peak_, needed);
    if (now_s - *lower_since_ >= fall_after_s_) {
      frames_ = lower_peak_;  // what the whole period needed, at most
      lower_since_.reset();   // the next step down needs another full period
    }
  } else {
    lower_since_.reset();
  }
  min_ = std::min(min_, frames_);
  max_ = std::max(max_, frames_);
}

ControlSchedule::ControlSchedule(float speed, bool paused) { entries_.push_back(Control{0, speed, paused}); }

void ControlSchedule::add(const Control& control) {
  // Everything announced for this frame or later is replaced: the newest word is the host's.
  while (entries_.size() > 1 && entries_.back().frame >= control.frame) entries_.pop_back();
  if (entries_.back().frame >= control.frame) {
    entries_.back().game_speed = control.game_speed;
    entries_.back().paused = control.paused;
    return;
  }
  entries_.push_back(control);
}

Control ControlSchedule::at(std::uint32_t frame) const {
  Control c = entries_.front();
  for (const Control& e : entries_)
    if (e.frame <= frame) c = e;
  return c;
}

}  // namespace kumite::net
