#include "net/hole_punch.h"

#include <algorithm>
#include <cstring>

namespace kumite::net {
namespace {

constexpr char kProbeMagic[8] = {'K', 'M', 'T', 'P', 'U', 'N', 'C', 'H'};

void put64(std::vector<std::uint8_t>& b, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint64_t get64(std::span<const std::uint8_t> b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | b[at + static_cast<std::size_t>(i)];
  return v;
}

}  // namespace

std::vector<std::uint8_t> encodeProbe(const Probe& p) {
  std::vector<std::uint8_t> b(kProbeMagic, kProbeMagic + 8);
  b.push_back(p.answer ? 2 : 1);
  put64(b, p.nonce);
  put64(b, p.sent_us);
  return b;
}

std::optional<Probe> decodeProbe(std::span<const std::uint8_t> b) {
  if (b.size() != kProbeBytes || std::memcmp(b.data(), kProbeMagic, 8) != 0 || (b[8] != 1 && b[8] != 2)) return std::nullopt;
  return Probe{b[8] == 2, get64(b, 9), get64(b, 17)};
}

std::optional<Datagram> answerProbe(const Datagram& d) {
  const auto p = decodeProbe(d.bytes);
  if (!p || p->answer) return std::nullopt;
  return Datagram{d.peer, encodeProbe({true, p->nonce, p->sent_us})};
}

HolePunch::HolePunch(UdpAddress peer, std::uint64_t nonce, Clock::time_point now, PunchTiming timing)
    : path_(peer), nonce_(nonce), timing_(timing), start_(now), next_probe_(now) {}

std::uint64_t HolePunch::microsSince(Clock::time_point now) const {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(now - start_).count());
}

std::vector<Datagram> HolePunch::poll(Clock::time_point now) {
  std::vector<Datagram> out;
  if (state_ == State::Probing && now - start_ >= timing_.timeout) state_ = State::Failed;
  const bool probing = state_ == State::Probing || (state_ == State::Open && keep_probing_);
  if (!probing || now < next_probe_) return out;
  out.push_back({path_, encodeProbe({false, nonce_, microsSince(now)})});
  ++probes_sent_;
  next_probe_ = std::max(next_probe_ + timing_.interval, now);
  return out;
}

bool HolePunch::onDatagram(const Datagram& d, Clock::time_point now, std::vector<Datagram>& replies) {
  const auto p = decodeProbe(d.bytes);
  if (!p) return false;
  // Only the peer's address counts; its port may differ from its code's when its NAT is
  // symmetric, and then the port the probe came from is the one that works.
  if (d.peer.ipv4 != path_.ipv4 || state_ == State::Failed) return true;
  if (!p->answer) {
    heard_ = true;
    if (state_ == State::Probing) path_ = d.peer;
    replies.push_back(*answerProbe(d));
    return true;
  }
  if (p->nonce != nonce_ || state_ != State::Probing) return true;
  const std::uint64_t now_us = microsSince(now);
  if (p->sent_us > now_us) return true;  // not a time of ours
  path_ = d.peer;
  rtt_ms_ = static_cast<double>(now_us - p->sent_us) / 1000.0;
  state_ = State::Open;
  return true;
}

}  // namespace kumite::net
