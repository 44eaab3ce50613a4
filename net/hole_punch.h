#pragma once
// UDP hole punching: two peers behind NATs that map nothing send each other probes from the
// socket their match will use (ENet's), to the public endpoint in the other's match code,
// until each NAT has seen an outgoing datagram to the other and lets the answers in. Like
// StunQuery it owns no socket: the caller sends what poll() returns and passes in what
// arrives, so the path it opens is the one ENet then connects over.
//
// Probe datagram (25 bytes): "KMTPUNCH", kind (1 probe, 2 answer), the sender's nonce
// (u64 LE), the probe's send time in µs of its sender's clock (u64 LE; an answer echoes it,
// which gives the round trip). Answering is stateless, so every host answers probes, with
// or without a hole punch of its own: a joiner learns in one round trip that a host is
// directly reachable.

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "net/datagram.h"

namespace kumite::net {

/// Bytes of a probe or an answer.
inline constexpr std::size_t kProbeBytes = 25;

/// A decoded probe datagram.
struct Probe {
  bool answer = false;        ///< false: a probe; true: the answer to one
  std::uint64_t nonce = 0;    ///< the sender's (probe) or the prober's (answer)
  std::uint64_t sent_us = 0;  ///< the probe's send time on the prober's clock
};

/// The 25 bytes of `p`.
std::vector<std::uint8_t> encodeProbe(const Probe& p);
/// A probe or answer, or nothing for anything else (ENet's datagrams, STUN, garbage).
std::optional<Probe> decodeProbe(std::span<const std::uint8_t> bytes);
/// The answer to a probe datagram `d` (sent back to its source), or nothing when `d` is no probe.
std::optional<Datagram> answerProbe(const Datagram& d);

/// Timing of a hole punch.
struct PunchTiming {
  std::chrono::milliseconds interval{100};   ///< between probes
  std::chrono::milliseconds timeout{30000};  ///< give up after this long with no answer
};

/// One side's probing of the other's public endpoint.
class HolePunch {
 public:
  using Clock = std::chrono::steady_clock;
  /// Where the punch is.
  enum class State { Probing, Open, Failed };

  /// Starts probing `peer`; `nonce` tells this run's answers from stale ones.
  HolePunch(UdpAddress peer, std::uint64_t nonce, Clock::time_point now, PunchTiming timing = {});

  /// The probes due now (none once Open or Failed, unless keepProbing()).
  std::vector<Datagram> poll(Clock::time_point now);
  /// Takes a received datagram: answers a probe (into `replies`), and an answer to one of ours
  /// opens the path. True if it was a probe datagram (consumed).
  bool onDatagram(const Datagram& d, Clock::time_point now, std::vector<Datagram>& replies);
  /// Probes go on after the path opened (the host does until the joiner's ENet connection
  /// arrives: its own NAT must keep seeing traffic to the joiner).
  void keepProbing(bool on) { keep_probing_ = on; }

  State state() const { return state_; }
  /// Where the other side's datagrams come from: its code's endpoint, or the port its NAT
  /// really gave it when that differs (a symmetric NAT) and a probe came from there.
  const UdpAddress& path() const { return path_; }
  /// The round trip of the first answer, ms (Open).
  double rttMs() const { return rtt_ms_; }
  /// Probes sent so far.
  int probesSent() const { return probes_sent_; }
  /// True once a probe of the other side got here (its NAT lets us in at least one way).
  bool heardFromPeer() const { return heard_; }

 private:
  std::uint64_t microsSince(Clock::time_point now) const;

  UdpAddress path_;
  std::uint64_t nonce_;
  PunchTiming timing_;
  Clock::time_point start_, next_probe_;
  State state_ = State::Probing;
  bool keep_probing_ = false, heard_ = false;
  double rtt_ms_ = 0;
  int probes_sent_ = 0;
};

}  // namespace kumite::net
