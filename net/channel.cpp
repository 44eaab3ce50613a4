#include "net/channel.h"

#include <algorithm>
#include <utility>

namespace kumite::net {
namespace {

Prefill prefillOf(const ChannelConfig& c, int fighter) {
  return Prefill{c.prefill_frames, c.prefill[static_cast<std::size_t>(fighter)]};
}

}  // namespace

PlayerChannel::PlayerChannel(Send send, const ChannelConfig& config)
    : send_(std::move(send)),
      config_(config),
      local_(prefillOf(config, config.local_fighter)),
      remote_(prefillOf(config, 1 - config.local_fighter)),
      out_(config.prefill_frames) {}

void PlayerChannel::push(FrameAction frame) {
  if (local_.add(frame) != ActionStream::Added::New) return;  // frames come in order: cannot happen
  out_.push(std::move(frame));
}

void PlayerChannel::sendBacklog(double now_ms) {
  if (const auto packet = out_.packet(config_.packet_budget_bytes)) send_(*packet);
  last_send_ms_ = now_ms;
}

void PlayerChannel::pump(double now_ms, double resend_ms) {
  // A new action goes out every frame with the backlog in it; only a frame without one
  // (a stall, a pause, the end) needs a repeat of its own.
  if (out_.size() > 0 && now_ms - last_send_ms_ >= resend_ms) sendBacklog(now_ms);
  if (ack_due_ && remote_.next() > 0) {
    send_(Ack{remote_.next() - 1});
    ack_due_ = false;
  }
}

PlayerChannel::Intake PlayerChannel::receive(const Actions& a, std::uint32_t session_frame) {
  Intake in;
  for (const FrameAction& f : a.frames) {
    if (f.frame > session_frame + config_.max_frames_ahead) {
      in.error = "the opponent sent an action for frame " + std::to_string(f.frame) + ", far ahead of frame " +
                 std::to_string(session_frame);
      return in;
    }
    const auto added = remote_.add(f);
    if (added == ActionStream::Added::Conflict) {
      in.error = "the opponent changed its action for frame " + std::to_string(f.frame);
      return in;
    }
    in.fresh += added == ActionStream::Added::New ? 1 : 0;
  }
  ack_due_ = true;
  return in;
}

void PlayerChannel::receive(const Ack& ack) {
  if (ack.frame < local_.next()) out_.ack(ack.frame);
}

std::vector<FinishedFrame> PlayerChannel::takeFinished() {
  std::vector<FinishedFrame> done;
  const int me = config_.local_fighter;
  for (; local_.has(next_finished_) && remote_.has(next_finished_); ++next_finished_) {
    FinishedFrame f;
    f.frame = next_finished_;
    const ActionStream& first = me == 0 ? local_ : remote_;
    const ActionStream& second = me == 0 ? remote_ : local_;
    f.actions = {first.at(f.frame), second.at(f.frame)};
    f.hud = {first.hudAt(f.frame), second.hudAt(f.frame)};
    done.push_back(f);
  }
  return done;
}

}  // namespace kumite::net
