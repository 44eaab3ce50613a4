#include "net/spectator_channel.h"

#include <utility>

namespace kumite::net {

SpectatorChannel::SpectatorChannel(Send send, std::string name, std::string address, double now_s)
    : send_(std::move(send)), opened_s_(now_s) {
  figures_.name = std::move(name);
  figures_.address = std::move(address);
}

bool SpectatorChannel::send(StreamEncoding encoding, std::vector<std::uint8_t> payload, std::uint32_t end_frame, double now_s) {
  Stream m;
  m.encoding = encoding;
  m.payload = std::move(payload);
  const std::size_t bytes = m.payload.size() + 6;
  if (!send_(m)) return false;
  figures_.payload_bytes += bytes;
  if (end_frame > sent_frame_ || in_flight_.empty()) in_flight_.push_back({end_frame, now_s});
  sent_frame_ = std::max(sent_frame_, end_frame);
  return true;
}

bool SpectatorChannel::receive(const StreamAck& ack) {
  if (ack.frame > sent_frame_) return ack.resync;  // an ack of what was never sent moves nothing
  figures_.acked_frame = std::max(figures_.acked_frame, ack.frame);
  while (!in_flight_.empty() && in_flight_.front().end_frame <= figures_.acked_frame) in_flight_.pop_front();
  return ack.resync;
}

bool SpectatorChannel::ignore(MessageType type) {
  ++figures_.ignored;
  return ignored_kinds_.insert(type).second;
}

double SpectatorChannel::lagSeconds(double now_s) const { return in_flight_.empty() ? 0.0 : now_s - in_flight_.front().sent_s; }

SpectatorFigures SpectatorChannel::figures(double now_s) const {
  SpectatorFigures f = figures_;
  f.seconds = now_s - opened_s_;
  return f;
}

}  // namespace kumite::net
