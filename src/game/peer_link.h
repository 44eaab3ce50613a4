#pragma once
// The connection under a peer session: the ENet transport, the handshake (Hello, Welcome,
// Refuse), round-trip probes (Ping/Pong) and the defence against everyone who is not the
// opponent or a welcomed spectator. It hands the session messages from the opponent and from
// spectators, decoded, each tagged with who sent it; strangers, third players, spectators
// beyond the limit and senders of garbage are refused or dropped here, with a line in the
// log, without the match noticing. A spectator runs the same link in the joiner's place
// (LinkConfig::role).
//
// Channels: 0 unreliable (Actions, Ack, Ping, Pong), 1 reliable (everything else). A lost
// reliable packet would hold back everything behind it on its channel, so the frequent
// small messages never wait for a StateHash or a Snapshot.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "net/lockstep.h"
#include "net/rendezvous.h"
#include "net/transport.h"
#include "net/wire.h"

namespace kumite::net {

/// Channel of the frequent unreliable messages.
inline constexpr std::uint8_t kFastChannel = 0;
/// Channel of the reliable ones.
inline constexpr std::uint8_t kReliableChannel = 1;

/// How a link is set up.
struct LinkConfig {
  bool host = true;
  std::string bind_address = "0.0.0.0";
  std::uint16_t port = kDefaultPort;  ///< host: where to listen
  Endpoint join;                      ///< joiner: where the host is
  std::string name;
  std::uint64_t model_hash = 0;
  std::uint64_t seed = 0;     ///< host: sent in its Hello and Welcome
  double start_distance = 0;  ///< host
  Welcome welcome;            ///< host: the match settings (input_delay 0: measure and choose)
  double frame_ms = 33.3;     ///< host: wall time of a frame at the start speed, for the first delay
  double plan_ms = 0;         ///< host: expected planning time of a frame, for the first delay
  int timeout_ms = 5000;
  /// Port mapping, STUN, hole punching. A joiner with `rendezvous.peer` set connects only once
  /// a punched path to the host is open; a host always answers probes.
  RendezvousConfig rendezvous;
  Role role = Role::Player;  ///< joiner: play, or only watch
  int max_spectators = 32;   ///< host: more are refused ("the host is full")
};

/// What service() reports.
struct LinkEvent {
  /// The kind of event.
  enum class Kind : std::uint8_t {
    Log,               ///< something worth a line (a refusal, a dropped stranger, ...)
    Started,           ///< the handshake completed: `welcome`, `hello` (the opponent's) are set
    Received,          ///< a message from the opponent
    Refused,           ///< joiner: the host turned us away (`text`); the link is closed
    Failed,            ///< the handshake could not complete (`text`); the link is closed
    Lost,              ///< the opponent went away without a goodbye (`text`; `timeout` if silent)
    ProtocolError,     ///< the opponent sent something undecodable (`text`); a Bye was sent
    SpectatorJoined,   ///< host: a spectator was welcomed (`peer`, `hello`, `text` its address)
    SpectatorMessage,  ///< host: `message` from spectator `peer`
    SpectatorLeft,     ///< host: spectator `peer` is gone (`text` why)
  };
  Kind kind = Kind::Log;
  std::string text;
  bool timeout = false;
  Message message;
  Welcome welcome;
  Hello hello;
  PeerId peer = 0;  ///< the spectator of a Spectator* event
};

/// The transport and the handshake of one peer.
class PeerLink {
 public:
  /// Listens (host) or starts connecting (joiner). Throws NetError if that fails.
  explicit PeerLink(const LinkConfig& config);

  /// Services the network without blocking (up to `timeout_ms`) and reports what happened.
  std::vector<LinkEvent> service(int timeout_ms = 0);
  /// Sends `message` to the opponent (reliable ones on channel 1). False when there is none.
  bool send(const Message& message);
  /// Puts what is queued on the wire now instead of at the next service() (a window may not
  /// call again for a whole drawn frame).
  void flush() { transport_.flush(); }
  /// Host: sends `message` to spectator `peer`. False when it is not a connected spectator.
  bool sendToSpectator(PeerId peer, const Message& message);
  /// Host: closes spectator `peer`'s connection (a SpectatorLeft event follows).
  void dropSpectator(PeerId peer, const std::string& reason);
  /// Host: spectators connected.
  std::size_t spectators() const { return spectators_.size(); }
  /// Sends Bye(code, reason) to the opponent and closes the connection once it is delivered.
  void leave(ByeCode code, const std::string& reason);
  /// True once the opponent's connection is gone (or never came).
  bool closed() const { return closed_; }
  /// True while an opponent is connected and welcomed.
  bool playing() const { return opponent_ != 0 && started_ && !closed_; }

  /// Host: the port listened on.
  std::uint16_t port() const { return transport_.port(); }
  /// The round-trip estimate to the opponent (or the candidate during the handshake).
  const RttEstimator& rtt() const { return rtt_; }
  /// Socket totals.
  TransportTotals totals() const { return transport_.totals(); }
  /// The opponent's "ip:port".
  const std::string& opponentAddress() const { return opponent_address_; }

 private:
  struct Conn {
    std::string address;
    bool said_hello = false;
    bool leaving = false;  // dropped: the disconnect is under way
    std::chrono::steady_clock::time_point since;
  };

  void onConnected(const TransportEvent& e, std::vector<LinkEvent>& out);
  void onReceived(const TransportEvent& e, std::vector<LinkEvent>& out);
  void onDisconnected(const TransportEvent& e, std::vector<LinkEvent>& out);
  void onStrangerMessage(PeerId id, Conn& conn, const Message& m, std::vector<LinkEvent>& out);
  void onHostMessage(const Message& m, std::vector<LinkEvent>& out);
  void onSpectatorHello(PeerId id, Conn& conn, const Hello& hello, std::vector<LinkEvent>& out);
  void onSpectatorReceived(const TransportEvent& e, std::vector<LinkEvent>& out);
  void refuse(PeerId id, const std::string& reason, std::vector<LinkEvent>& out);
  void drop(PeerId id, const std::string& reason, std::vector<LinkEvent>& out);
  void probe();
  // Pumps port mapping, STUN and hole punching; a joiner connects when its punched path opens.
  void serviceRendezvous(std::vector<LinkEvent>& out);
  // Host: drops connections that said no Hello within the timeout (a stranger holding a slot).
  void dropSilent(std::vector<LinkEvent>& out);
  void loseSilentOpponent(std::vector<LinkEvent>& out);
  std::string silenceText() const;
  void finishHostHandshake(std::vector<LinkEvent>& out);
  bool sendTo(PeerId id, const Message& m);
  std::uint64_t nowUs() const;
  Hello ownHello() const;

  LinkConfig config_;
  Transport transport_;
  std::chrono::steady_clock::time_point start_;
  std::map<PeerId, Conn> conns_;
  std::set<PeerId> spectators_;  // host: welcomed spectators
  PeerId opponent_ = 0;          // the joiner's host, or the host's candidate/joiner
  std::string opponent_address_;
  Hello opponent_hello_;
  bool started_ = false, closed_ = false, leaving_ = false;
  std::optional<std::chrono::steady_clock::time_point> candidate_since_;
  std::unique_ptr<Rendezvous> rendezvous_;  // after transport_: it is given the transport's socket
  RttEstimator rtt_;
  std::uint32_t ping_sequence_ = 0;
  std::chrono::steady_clock::time_point last_ping_{};
  std::chrono::steady_clock::time_point heard_{};  // when the opponent last sent a message
};

}  // namespace kumite::net
