#pragma once
// STUN (RFC 5389) Binding queries: the public address and port a NAT gives this socket, seen
// from a STUN server outside. The query is a state machine without a socket of its own: the
// caller sends what poll() returns and hands over datagrams from the same socket, so the
// answer describes the very socket the match uses (ENet's).
//
// When the server names a second address of its own (RFC 5780 OTHER-ADDRESS, as coturn does
// when it listens on two addresses), a second Binding to it tells whether the NAT keeps the
// same public port for another destination; a NAT that does not (a "symmetric" NAT) defeats
// hole punching from a peer whose NAT is symmetric too.

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "net/datagram.h"

namespace kumite::net {

/// The default STUN server of `kumite host` and `kumite join --code-out`: Google's public one,
/// the best known free STUN server (documented in the README; `--stun none` to skip).
inline constexpr const char* kDefaultStunServer = "stun.l.google.com:19302";
/// The port of a STUN server named without one.
inline constexpr std::uint16_t kStunPort = 3478;

/// A decoded Binding success response.
struct StunResponse {
  std::array<std::uint8_t, 12> transaction{};
  std::optional<UdpAddress> mapped;  ///< XOR-MAPPED-ADDRESS, else MAPPED-ADDRESS
  std::optional<UdpAddress> other;   ///< OTHER-ADDRESS (RFC 5780) or CHANGED-ADDRESS (RFC 3489)
};

/// A Binding request with `transaction` as its id (20 bytes, no attributes).
std::vector<std::uint8_t> encodeStunBindingRequest(const std::array<std::uint8_t, 12>& transaction);
/// True when `bytes` has a STUN header with the RFC 5389 magic cookie (so it is not ENet's).
bool looksLikeStun(std::span<const std::uint8_t> bytes);
/// Decodes a Binding success response; nothing for anything else, malformed input included.
std::optional<StunResponse> decodeStunBindingResponse(std::span<const std::uint8_t> bytes);
/// A Binding success response to a request (for tests: a STUN server in a few lines).
std::vector<std::uint8_t> encodeStunBindingResponse(const std::array<std::uint8_t, 12>& transaction, const UdpAddress& mapped,
                                                    const std::optional<UdpAddress>& other = std::nullopt);

/// Timing of a query. The defaults answer within 3 s or give up.
struct StunTiming {
  std::chrono::milliseconds first_resend{250};  ///< then doubling
  std::chrono::milliseconds timeout{3000};      ///< per Binding (the second one gets its own)
};

/// One public-address query: a Binding to the server, then, if it names a second address,
/// a Binding to that.
class StunQuery {
 public:
  using Clock = std::chrono::steady_clock;
  /// What the query has found out.
  enum class State { Asking, Done, Failed };

  /// Starts asking `server`; transaction ids come from `seed` (random in programs, fixed in tests).
  StunQuery(UdpAddress server, std::uint64_t seed, Clock::time_point now, StunTiming timing = {});

  /// The datagrams to send now (first requests and resends).
  std::vector<Datagram> poll(Clock::time_point now);
  /// Takes a datagram received on the socket; true if it was an answer to this query.
  bool onDatagram(const Datagram& d, Clock::time_point now);

  State state() const { return state_; }
  /// The public address of the socket (Done).
  const UdpAddress& mapped() const { return mapped_; }
  /// True: the NAT gave the second destination another port; false: the same; nothing: unknown
  /// (the server names no second address, or it did not answer).
  std::optional<bool> symmetric() const { return symmetric_; }
  /// One line for a person: what was found, or why not.
  const std::string& outcome() const { return outcome_; }
  /// Round trip of the first answer, ms.
  double rttMs() const { return rtt_ms_; }

 private:
  struct Ask {
    UdpAddress to;
    std::array<std::uint8_t, 12> transaction{};
    Clock::time_point started, next_send;
    std::chrono::milliseconds resend{0};
  };
  void begin(const UdpAddress& to, Clock::time_point now);
  void finish(State state, std::string outcome);

  UdpAddress server_;
  std::uint64_t seed_;
  StunTiming timing_;
  State state_ = State::Asking;
  Ask ask_;              // the Binding under way (the last one once finished)
  bool second_ = false;  // the Binding to the server's other address is under way
  UdpAddress mapped_;
  std::optional<bool> symmetric_;
  std::string outcome_;
  double rtt_ms_ = 0;
};

}  // namespace kumite::net
