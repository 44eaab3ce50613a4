#pragma once
// A thin wrapper of ENet in ENet's own style: one pump call, service(), returns tagged events
// (connected, received, disconnected); send() and disconnect() act on peers named by id.
// It moves bytes only: what the bytes mean is wire.h's business.
//
// ENet facts the caller should know (DESIGN.md, "Lockstep over ENet"): the first RTT estimate
// is 500 ms until acknowledgements arrive; an unreliable packet larger than the MTU (~1400
// bytes) is sent by ENet as reliable fragments; ENet's throttle may drop unreliable packets;
// nothing happens on the wire, timeouts included, unless service() keeps being called.
// A Transport is used from one thread.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "net/datagram.h"
#include "net/endpoint.h"

namespace kumite::net {

/// A network operation that failed: cannot bind, cannot resolve, no free peer slot.
class NetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Keeps ENet initialized while at least one guard lives; enet_initialize and
/// enet_deinitialize are not counted by ENet itself, so every user holds one of these.
class EnetLibrary {
 public:
  /// Initializes ENet if no other guard is alive; throws NetError if that fails.
  EnetLibrary();
  /// Deinitializes ENet when the last guard goes.
  ~EnetLibrary();
  EnetLibrary(const EnetLibrary&) = delete;
  EnetLibrary& operator=(const EnetLibrary&) = delete;
};

/// A connection's id, unique within one Transport for its lifetime (never reused); 0 is none.
using PeerId = std::uint32_t;

/// How a Transport is set up. The defaults suit internet play.
struct TransportConfig {
  std::string bind_address = "0.0.0.0";                   ///< listening only: the local address to bind
  std::size_t max_peers = 8;                              ///< simultaneous connections (leave room to refuse with a reason)
  std::uint8_t channels = 2;                              ///< channels per connection (0 .. channels-1)
  std::uint32_t timeout_ms = 5000;                        ///< a peer whose acknowledgements stop for this long is lost
  std::uint32_t ping_interval_ms = 500;                   ///< keep-alive interval while nothing reliable is sent
  std::size_t max_packet_bytes = std::size_t{64} * 1024;  ///< larger incoming packets are discarded by ENet
};

/// Why a connection ended.
enum class DisconnectReason : std::uint8_t {
  Closed,   ///< the other side (or this one, by disconnect()) closed it
  Timeout,  ///< nothing came back for TransportConfig::timeout_ms (or a connect went unanswered)
};

/// What service() reports (ENet's ENetEvent, with an id instead of a pointer).
struct TransportEvent {
  /// The kind of event.
  enum class Kind : std::uint8_t { Connected, Received, Disconnected };
  Kind kind = Kind::Received;
  PeerId peer = 0;
  std::string address;                                 ///< Connected: the peer's "ip:port"
  std::uint8_t channel = 0;                            ///< Received
  std::vector<std::uint8_t> bytes;                     ///< Received: the packet
  DisconnectReason reason = DisconnectReason::Closed;  ///< Disconnected
};

/// Figures of one connection.
struct PeerInfo {
  std::string address;     ///< "ip:port"
  bool connected = false;  ///< false while the connection is being set up or closed
  double rtt_ms = 0;       ///< ENet's smoothed round-trip time
  double rtt_variance_ms = 0;
  double packet_loss = 0;            ///< ENet's estimate, fraction of reliable packets lost
  std::uint64_t bytes_sent = 0;      ///< payload bytes given to send()
  std::uint64_t bytes_received = 0;  ///< payload bytes received
};

/// Totals of the whole transport, counted on the UDP socket (ENet headers included).
struct TransportTotals {
  std::uint64_t bytes_in = 0;
  std::uint64_t bytes_out = 0;
  std::uint64_t datagrams_in = 0;
  std::uint64_t datagrams_out = 0;
};

/// One ENet host: listening for peers, connecting to them, or both.
class Transport {
 public:
  /// Listens on `port` of config.bind_address (port 0: the system picks one; see port()).
  /// Throws NetError if the address cannot be bound.
  static Transport listen(std::uint16_t port, const TransportConfig& config = {});
  /// A transport that only connects out (its socket gets an ephemeral port).
  static Transport client(const TransportConfig& config = {});

  /// Takes over the host and its connections; the moved-from Transport may only be
  /// destroyed or assigned to.
  Transport(Transport&&) noexcept;
  /// Closes this transport's connections (as the destructor does) and takes over `other`'s.
  Transport& operator=(Transport&& other) noexcept;
  /// Tells every peer the connection is closed (a last datagram, not waited for).
  ~Transport();

  /// Starts connecting to `to`; a Connected or Disconnected(Timeout) event follows. Throws
  /// NetError if the host cannot be resolved or every peer slot is in use.
  PeerId connect(const Endpoint& to);
  /// Waits up to `timeout_ms` for something to happen, sends what is queued, and returns
  /// every event that is ready (empty when the time ran out).
  std::vector<TransportEvent> service(int timeout_ms);
  /// Queues `bytes` for `peer` on `channel`; reliable packets arrive once and in order,
  /// unreliable ones (sequenced) may be lost but never arrive out of order. False when the
  /// peer is not connected, the channel does not exist or the packet is too large.
  bool send(PeerId peer, std::uint8_t channel, std::span<const std::uint8_t> bytes, bool reliable);
  /// Sends what is queued now, without waiting for service().
  void flush();
  /// Closes the connection after the queued packets are delivered; a Disconnected(Closed)
  /// event follows on both sides.
  void disconnect(PeerId peer);

  /// The local port (the one chosen when listening on port 0; 0 for a client before it sent).
  std::uint16_t port() const;
  /// Figures of `peer`, or nothing for an unknown id.
  std::optional<PeerInfo> peer(PeerId peer) const;
  /// Every peer known, connected or in the middle of connecting.
  std::vector<PeerId> peers() const;
  /// Socket totals since creation.
  TransportTotals totals() const;

  /// Sends one datagram from this transport's own socket, beside ENet's traffic (STUN
  /// queries, hole-punching probes: their answers must describe and reach this socket).
  /// False if the socket refused it.
  bool sendDatagram(const Datagram& d);
  /// Names the received datagrams that are not ENet's: service() keeps those for
  /// takeDatagrams() instead of handing them to ENet (which would drop them as garbage).
  void claimDatagrams(std::function<bool(std::span<const std::uint8_t>)> is_ours);
  /// The claimed datagrams received since the last call (at most a few hundred are kept).
  std::vector<Datagram> takeDatagrams();

 private:
  struct Impl;
  explicit Transport(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace kumite::net
