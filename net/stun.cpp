#include "net/stun.h"

namespace kumite::net {
namespace {

constexpr std::uint32_t kCookie = 0x2112A442;
constexpr std::uint16_t kBindingRequest = 0x0001;
constexpr std::uint16_t kBindingSuccess = 0x0101;
constexpr std::uint16_t kMappedAddress = 0x0001;
constexpr std::uint16_t kChangedAddress = 0x0005;
constexpr std::uint16_t kXorMappedAddress = 0x0020;
constexpr std::uint16_t kOtherAddress = 0x802C;
constexpr std::size_t kHeaderBytes = 20;

std::uint16_t u16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>((b[at] << 8) | b[at + 1]);
}
std::uint32_t u32(std::span<const std::uint8_t> b, std::size_t at) {
  return (static_cast<std::uint32_t>(b[at]) << 24) | (static_cast<std::uint32_t>(b[at + 1]) << 16) |
         (static_cast<std::uint32_t>(b[at + 2]) << 8) | b[at + 3];
}
void put16(std::vector<std::uint8_t>& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v >> 8));
  b.push_back(static_cast<std::uint8_t>(v));
}
void put32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  put16(b, static_cast<std::uint16_t>(v >> 16));
  put16(b, static_cast<std::uint16_t>(v));
}

std::vector<std::uint8_t> header(std::uint16_t type, const std::array<std::uint8_t, 12>& transaction) {
  std::vector<std::uint8_t> b;
  put16(b, type);
  put16(b, 0);
  put32(b, kCookie);
  b.insert(b.end(), transaction.begin(), transaction.end());
  return b;
}

// An IPv4 address attribute's value (family 1); XOR-MAPPED-ADDRESS is XORed with the cookie.
std::optional<UdpAddress> addressValue(std::span<const std::uint8_t> v, bool xored) {
  if (v.size() < 8 || v[1] != 0x01) return std::nullopt;  // IPv6 (family 2) is not ours: ENet speaks IPv4
  UdpAddress a;
  a.port = u16(v, 2);
  a.ipv4 = u32(v, 4);
  if (xored) {
    a.port = static_cast<std::uint16_t>(a.port ^ (kCookie >> 16));
    a.ipv4 ^= kCookie;
  }
  return a;
}

void putAddress(std::vector<std::uint8_t>& b, std::uint16_t type, const UdpAddress& a, bool xored) {
  put16(b, type);
  put16(b, 8);
  b.push_back(0);
  b.push_back(0x01);
  put16(b, xored ? static_cast<std::uint16_t>(a.port ^ (kCookie >> 16)) : a.port);
  put32(b, xored ? a.ipv4 ^ kCookie : a.ipv4);
}

std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::vector<std::uint8_t> encodeStunBindingRequest(const std::array<std::uint8_t, 12>& transaction) {
  return header(kBindingRequest, transaction);
}

bool looksLikeStun(std::span<const std::uint8_t> b) {
  return b.size() >= kHeaderBytes && (b[0] & 0xC0) == 0 && u32(b, 4) == kCookie && u16(b, 2) % 4 == 0;
}

std::optional<StunResponse> decodeStunBindingResponse(std::span<const std::uint8_t> b) {
  if (!looksLikeStun(b) || u16(b, 0) != kBindingSuccess) return std::nullopt;
  const std::size_t length = u16(b, 2);
  if (kHeaderBytes + length > b.size()) return std::nullopt;
  StunResponse r;
  std::copy(b.begin() + 8, b.begin() + 20, r.transaction.begin());
  std::optional<UdpAddress> plain;
  std::size_t at = kHeaderBytes;
  const std::size_t end = kHeaderBytes + length;
  while (at + 4 <= end) {
    const std::uint16_t type = u16(b, at);
    const std::size_t size = u16(b, at + 2);
    if (at + 4 + size > end) return std::nullopt;
    const auto value = b.subspan(at + 4, size);
    if (type == kXorMappedAddress)
      r.mapped = addressValue(value, true);
    else if (type == kMappedAddress)
      plain = addressValue(value, false);
    else if (type == kOtherAddress || (type == kChangedAddress && !r.other))
      r.other = addressValue(value, false);
    at += 4 + (size + 3) / 4 * 4;
  }
  if (!r.mapped) r.mapped = plain;
  return r;
}

std::vector<std::uint8_t> encodeStunBindingResponse(const std::array<std::uint8_t, 12>& transaction, const UdpAddress& mapped,
                                                    const std::optional<UdpAddress>& other) {
  std::vector<std::uint8_t> b = header(kBindingSuccess, transaction);
  putAddress(b, kXorMappedAddress, mapped, true);
  if (other) putAddress(b, kOtherAddress, *other, false);
  const std::size_t length = b.size() - kHeaderBytes;
  b[2] = static_cast<std::uint8_t>(length >> 8);
  b[3] = static_cast<std::uint8_t>(length);
  return b;
}

StunQuery::StunQuery(UdpAddress server, std::uint64_t seed, Clock::time_point now, StunTiming timing)
    : server_(server), seed_(seed), timing_(timing) {
  begin(server, now);
}

void StunQuery::begin(const UdpAddress& to, Clock::time_point now) {
  ask_.to = to;
  for (std::size_t i = 0; i < 12; i += 6) {
    const std::uint64_t r = splitmix(seed_);
    for (std::size_t k = 0; k < 6; ++k) ask_.transaction[i + k] = static_cast<std::uint8_t>(r >> (8 * k));
  }
  ask_.started = now;
  ask_.next_send = now;
  ask_.resend = timing_.first_resend;
}

void StunQuery::finish(State state, std::string outcome) {
  state_ = state;
  outcome_ = std::move(outcome);
}

std::vector<Datagram> StunQuery::poll(Clock::time_point now) {
  std::vector<Datagram> out;
  if (state_ != State::Asking) return out;
  if (now - ask_.started >= timing_.timeout) {
    const long ms = static_cast<long>(timing_.timeout.count());
    if (!second_) {
      finish(State::Failed, "STUN server " + server_.text() + " did not answer in " + std::to_string(ms) + " ms");
    } else {
      finish(State::Done, "STUN server " + server_.text() + " sees this socket as " + mapped_.text() + " (its second address " +
                              ask_.to.text() + " did not answer: NAT behaviour unknown)");
    }
    return out;
  }
  if (now >= ask_.next_send) {
    out.push_back({ask_.to, encodeStunBindingRequest(ask_.transaction)});
    ask_.next_send = now + ask_.resend;
    ask_.resend *= 2;
  }
  return out;
}

bool StunQuery::onDatagram(const Datagram& d, Clock::time_point now) {
  if (state_ != State::Asking || d.peer != ask_.to) return false;
  const auto r = decodeStunBindingResponse(d.bytes);
  if (!r || r->transaction != ask_.transaction) return false;
  if (!r->mapped) {
    finish(State::Failed, "STUN server " + server_.text() + " answered without an IPv4 address");
    return true;
  }
  if (!second_) {
    mapped_ = *r->mapped;
    rtt_ms_ = std::chrono::duration<double, std::milli>(now - ask_.started).count();
    // RFC 5780's mapping test: the same server port on its other IP (coturn listens on both).
    if (r->other && r->other->ipv4 != server_.ipv4 && r->other->ipv4 != 0) {
      second_ = true;
      begin({r->other->ipv4, server_.port}, now);
      return true;
    }
    finish(State::Done, "STUN server " + server_.text() + " sees this socket as " + mapped_.text());
    return true;
  }
  symmetric_ = *r->mapped != mapped_;
  finish(State::Done, "STUN server " + server_.text() + " sees this socket as " + mapped_.text() +
                          (*symmetric_ ? "; to its second address it was " + r->mapped->text() +
                                             ": this NAT gives every destination its own port (symmetric)"
                                       : "; the same to its second address: this NAT keeps one port for all destinations"));
  return true;
}

}  // namespace kumite::net
