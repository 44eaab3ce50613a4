#include "game/peer_link.h"

#include <algorithm>
#include <cstdio>

#include "kumite/sim/hash.h"

namespace kumite::net {
namespace {

using Clock = std::chrono::steady_clock;

// Round trips the host measures before it chooses the first input delay; it waits at most
// kHandshakeProbeMs for them.
constexpr int kHandshakeProbes = 3;
constexpr int kHandshakeProbeMs = 1500;
constexpr int kPingIntervalMs = 250;

TransportConfig transportConfig(const LinkConfig& c) {
  TransportConfig t;
  t.bind_address = c.bind_address;
  t.timeout_ms = static_cast<std::uint32_t>(c.timeout_ms);
  // Room for the spectators and a few strangers at once, so a third player or a spectator
  // beyond the limit hears a reason instead of nothing.
  t.max_peers = 8 + static_cast<std::size_t>(std::max(0, c.max_spectators));
  t.channels = 2;
  return t;
}

bool reliable(const Message& m) {
  const MessageType t = typeOf(m);
  return !(t == MessageType::Actions || t == MessageType::Ack || t == MessageType::Ping || t == MessageType::Pong ||
           t == MessageType::StreamAck);
}

// A Hello of another protocol version cannot be decoded, but its first 7 bytes never change:
// type, magic, version. Recognizing them lets the host answer with the reason.
bool looksLikeHello(const std::vector<std::uint8_t>& b) {
  if (b.size() < 7 || b[0] != static_cast<std::uint8_t>(MessageType::Hello)) return false;
  const std::uint32_t magic = b[1] | (b[2] << 8) | (b[3] << 16) | (static_cast<std::uint32_t>(b[4]) << 24);
  return magic == kMagic;
}

std::string shortHash(std::uint64_t h) { return hashHex(h); }

}  // namespace

PeerLink::PeerLink(const LinkConfig& config)
    : config_(config),
      transport_(config.host ? Transport::listen(config.port, transportConfig(config))
                             : Transport::client(transportConfig(config))),
      start_(Clock::now()) {
  if (config_.host || config_.rendezvous.peer) rendezvous_ = std::make_unique<Rendezvous>(config_.rendezvous, transport_);
  if (!config_.host && !config_.rendezvous.peer) {
    opponent_ = transport_.connect(config_.join);
    opponent_address_ = config_.join.text();
  }
}

void PeerLink::serviceRendezvous(std::vector<LinkEvent>& out) {
  if (started_) rendezvous_->connected(opponent_address_);  // probing stops; the mapping stays and is renewed
  for (RendezvousEvent& r : rendezvous_->service(transport_)) {
    if (r.kind == RendezvousEvent::Kind::Code) continue;  // also in a Log line
    if (r.kind == RendezvousEvent::Kind::Connect && opponent_ == 0 && !closed_) {
      config_.join = r.to;
      opponent_ = transport_.connect(r.to);
      opponent_address_ = r.to.text();
      continue;
    }
    LinkEvent ev;
    ev.text = std::move(r.text);
    if (r.kind == RendezvousEvent::Kind::Failed && !started_) {
      ev.kind = LinkEvent::Kind::Failed;
      closed_ = true;
    }
    out.push_back(std::move(ev));
  }
}

std::uint64_t PeerLink::nowUs() const {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start_).count());
}

Hello PeerLink::ownHello() const {
  Hello h;
  h.model_hash = config_.model_hash;
  h.role = config_.host ? Role::Player : config_.role;
  h.name = config_.name;
  if (config_.host) {
    h.seed = config_.seed;
    h.start_distance = config_.start_distance;
  }
  return h;
}

bool PeerLink::sendTo(PeerId id, const Message& m) {
  const auto bytes = encode(m);
  return transport_.send(id, reliable(m) ? kReliableChannel : kFastChannel, bytes, reliable(m));
}

bool PeerLink::send(const Message& message) {
  if (!playing() || leaving_) return false;
  return sendTo(opponent_, message);
}

bool PeerLink::sendToSpectator(PeerId peer, const Message& message) {
  return spectators_.contains(peer) && sendTo(peer, message);
}

void PeerLink::dropSpectator(PeerId peer, const std::string& reason) {
  if (!spectators_.contains(peer)) return;
  Bye bye;
  bye.code = ByeCode::Quit;
  bye.reason = reason.substr(0, kMaxReasonBytes);
  if (!textProblem(bye.reason, kMaxReasonBytes).empty()) bye.reason = "dropped";
  sendTo(peer, bye);
  transport_.disconnect(peer);
  conns_[peer].leaving = true;
}

void PeerLink::leave(ByeCode code, const std::string& reason) {
  if (closed_ || leaving_ || opponent_ == 0) {
    closed_ = closed_ || opponent_ == 0;
    return;
  }
  Bye bye;
  bye.code = code;
  bye.reason = reason.substr(0, kMaxReasonBytes);
  if (!textProblem(bye.reason, kMaxReasonBytes).empty()) bye.reason = "bye";
  sendTo(opponent_, bye);
  transport_.disconnect(opponent_);
  leaving_ = true;
}

void PeerLink::refuse(PeerId id, const std::string& reason, std::vector<LinkEvent>& out) {
  Refuse r;
  r.reason = reason.substr(0, kMaxReasonBytes);
  sendTo(id, r);
  transport_.disconnect(id);
  conns_[id].leaving = true;
  LinkEvent e;
  e.text = "refused " + conns_[id].address + ": " + reason;
  out.push_back(std::move(e));
}

void PeerLink::drop(PeerId id, const std::string& reason, std::vector<LinkEvent>& out) {
  transport_.disconnect(id);
  conns_[id].leaving = true;
  LinkEvent e;
  e.text = "dropped " + conns_[id].address + ": " + reason;
  out.push_back(std::move(e));
}

void PeerLink::probe() {
  if (opponent_ == 0 || leaving_) return;
  const auto now = Clock::now();
  if (now - last_ping_ < std::chrono::milliseconds(kPingIntervalMs)) return;
  last_ping_ = now;
  sendTo(opponent_, Ping{++ping_sequence_, nowUs()});
}

std::vector<LinkEvent> PeerLink::service(int timeout_ms) {
  std::vector<LinkEvent> out;
  if (closed_ && spectators_.empty()) return out;
  std::vector<TransportEvent> events;
  try {
    events = transport_.service(timeout_ms);
  } catch (const NetError& e) {
    LinkEvent ev;
    ev.kind = started_ ? LinkEvent::Kind::Lost : LinkEvent::Kind::Failed;
    ev.text = e.what();
    closed_ = true;
    out.push_back(std::move(ev));
    return out;
  }
  for (const TransportEvent& e : events) {
    if (spectators_.contains(e.peer)) {  // spectators are served before, during and after the match
      if (e.kind == TransportEvent::Kind::Received) onSpectatorReceived(e, out);
      if (e.kind == TransportEvent::Kind::Disconnected) onDisconnected(e, out);
      continue;
    }
    if (closed_) continue;
    switch (e.kind) {
      case TransportEvent::Kind::Connected: onConnected(e, out); break;
      case TransportEvent::Kind::Received: onReceived(e, out); break;
      case TransportEvent::Kind::Disconnected: onDisconnected(e, out); break;
    }
  }
  if (rendezvous_ && !closed_) serviceRendezvous(out);
  if (!closed_ && (started_ || candidate_since_ || !config_.host)) probe();
  if (config_.host && !started_ && candidate_since_ && !closed_) finishHostHandshake(out);
  if (config_.host) dropSilent(out);
  loseSilentOpponent(out);
  return out;
}

// ENet gives a peer up only when a resend times out, and its resends back off, so a vanished
// opponent would be noticed 1 to 2 timeouts after its last packet: the link keeps the promise
// of --timeout-ms itself (a live opponent answers the pings every 250 ms).
void PeerLink::loseSilentOpponent(std::vector<LinkEvent>& out) {
  if (!started_ || closed_ || leaving_ || heard_ == Clock::time_point{}) return;
  if (Clock::now() - heard_ < std::chrono::milliseconds(config_.timeout_ms)) return;
  closed_ = true;
  LinkEvent ev;
  ev.kind = LinkEvent::Kind::Lost;
  ev.timeout = true;
  ev.text = silenceText();
  out.push_back(std::move(ev));
}

std::string PeerLink::silenceText() const {
  return "the opponent stopped answering for " + std::to_string(config_.timeout_ms) + " ms";
}

void PeerLink::dropSilent(std::vector<LinkEvent>& out) {
  const auto now = Clock::now();
  std::vector<PeerId> silent;
  for (const auto& [id, c] : conns_)
    if (!c.said_hello && !c.leaving && now - c.since > std::chrono::milliseconds(config_.timeout_ms)) silent.push_back(id);
  for (PeerId id : silent) drop(id, "said no Hello in " + std::to_string(config_.timeout_ms) + " ms", out);
}

void PeerLink::onConnected(const TransportEvent& e, std::vector<LinkEvent>& out) {
  Conn& c = conns_[e.peer];
  c.address = e.address;
  c.since = Clock::now();
  if (config_.host) return;  // a joiner's Hello comes first
  opponent_address_ = e.address;
  sendTo(opponent_, ownHello());
  LinkEvent ev;
  ev.text = "connected to " + e.address + ", waiting for the host's welcome";
  out.push_back(std::move(ev));
}

void PeerLink::onReceived(const TransportEvent& e, std::vector<LinkEvent>& out) {
  Conn& conn = conns_[e.peer];
  Message m;
  try {
    m = decode(e.bytes);
  } catch (const DecodeError& err) {
    if (e.peer == opponent_ && (started_ || !config_.host)) {
      // The opponent itself: the match cannot go on, but it ends with the reason, not a crash.
      leave(ByeCode::ProtocolError, std::string("could not decode your message: ") + err.what());
      LinkEvent ev;
      ev.kind = started_ ? LinkEvent::Kind::ProtocolError : LinkEvent::Kind::Failed;
      ev.text = std::string("the opponent sent undecodable data: ") + err.what();
      out.push_back(std::move(ev));
      return;
    }
    if (!conn.said_hello && looksLikeHello(e.bytes)) {
      refuse(e.peer, err.what(), out);
    } else {
      drop(e.peer, err.what(), out);
    }
    return;
  }
  if (e.peer == opponent_) heard_ = Clock::now();
  if (config_.host && e.peer != opponent_) return onStrangerMessage(e.peer, conn, m, out);
  if (config_.host && !started_) return onStrangerMessage(e.peer, conn, m, out);  // the candidate
  if (!config_.host && !started_) return onHostMessage(m, out);
  if (const auto* ping = std::get_if<Ping>(&m)) {
    sendTo(e.peer, Pong{ping->sequence, ping->sent_us});
    return;
  }
  if (const auto* pong = std::get_if<Pong>(&m)) {
    const std::uint64_t now = nowUs();
    if (pong->sent_us <= now) rtt_.add(static_cast<double>(now - pong->sent_us) / 1000.0, static_cast<double>(now) / 1000.0);
    return;
  }
  if (std::holds_alternative<Hello>(m) || std::holds_alternative<Welcome>(m) || std::holds_alternative<Refuse>(m)) return;
  LinkEvent ev;
  ev.kind = LinkEvent::Kind::Received;
  ev.message = std::move(m);
  out.push_back(std::move(ev));
}

void PeerLink::onStrangerMessage(PeerId id, Conn& conn, const Message& m, std::vector<LinkEvent>& out) {
  if (const auto* hello = std::get_if<Hello>(&m)) {
    if (conn.said_hello) return drop(id, "said Hello twice", out);
    conn.said_hello = true;
    const std::string who = "'" + hello->name + "'";
    if (hello->role == Role::Spectator) return onSpectatorHello(id, conn, *hello, out);
    if (opponent_ != 0) return refuse(id, "the match is full: " + config_.name + " is already playing another player", out);
    if (hello->model_hash != config_.model_hash)
      return refuse(id,
                    "the game data differ: the host's model hash is " + shortHash(config_.model_hash) + ", " + who + " has " +
                        shortHash(hello->model_hash) + " (both need the same data/ folder and version)",
                    out);
    opponent_ = id;
    opponent_address_ = conn.address;
    opponent_hello_ = *hello;
    candidate_since_ = Clock::now();
    sendTo(id, ownHello());
    LinkEvent ev;
    ev.text = "player " + who + " joined from " + conn.address + ", measuring the round trip";
    ev.hello = *hello;
    out.push_back(std::move(ev));
    return;
  }
  // A joiner probes right after its Hello, unreliably on the other channel: when the Hello is
  // lost and repeated, a Ping or Pong can come first. Only other messages give a stranger away.
  if (!conn.said_hello && (std::holds_alternative<Ping>(m) || std::holds_alternative<Pong>(m))) return;
  if (!conn.said_hello) return drop(id, std::string("sent ") + std::string(messageName(typeOf(m))) + " before its Hello", out);
  if (id != opponent_) return drop(id, "only the opponent may send " + std::string(messageName(typeOf(m))), out);
  // The candidate, between its Hello and the Welcome: only probes make sense.
  if (const auto* ping = std::get_if<Ping>(&m)) sendTo(id, Pong{ping->sequence, ping->sent_us});
  if (const auto* pong = std::get_if<Pong>(&m)) {
    const std::uint64_t now = nowUs();
    if (pong->sent_us <= now) rtt_.add(static_cast<double>(now - pong->sent_us) / 1000.0, static_cast<double>(now) / 1000.0);
    last_ping_ = {};  // probe again at once: the Welcome waits for these
  }
}

void PeerLink::onSpectatorHello(PeerId id, Conn& conn, const Hello& hello, std::vector<LinkEvent>& out) {
  const std::string who = "'" + hello.name + "'";
  if (!config_.host || config_.max_spectators <= 0) return refuse(id, "this host takes no spectators", out);
  if (hello.model_hash != config_.model_hash)
    return refuse(id,
                  "the game data differ: the host's model hash is " + shortHash(config_.model_hash) + ", spectator " + who +
                      " has " + shortHash(hello.model_hash) + " (both need the same data/ folder and version)",
                  out);
  if (spectators_.size() >= static_cast<std::size_t>(config_.max_spectators))
    return refuse(id,
                  "the host is full: " + std::to_string(spectators_.size()) + " spectators are watching (at most " +
                      std::to_string(config_.max_spectators) + ")",
                  out);
  spectators_.insert(id);
  sendTo(id, ownHello());
  Welcome w = config_.welcome;
  w.fighter = kSpectatorSeat;
  w.seed = config_.seed;
  w.start_distance = config_.start_distance;
  sendTo(id, w);
  LinkEvent ev;
  ev.kind = LinkEvent::Kind::SpectatorJoined;
  ev.peer = id;
  ev.hello = hello;
  ev.text = conn.address;
  out.push_back(std::move(ev));
}

void PeerLink::onSpectatorReceived(const TransportEvent& e, std::vector<LinkEvent>& out) {
  Message m;
  try {
    m = decode(e.bytes);
  } catch (const DecodeError& err) {
    dropSpectator(e.peer, std::string("could not decode your message: ") + err.what());
    LinkEvent ev;
    ev.text = "dropped spectator " + conns_[e.peer].address + ": it sent undecodable data: " + err.what();
    out.push_back(std::move(ev));
    return;
  }
  if (const auto* ping = std::get_if<Ping>(&m)) {
    sendTo(e.peer, Pong{ping->sequence, ping->sent_us});
    return;
  }
  if (std::holds_alternative<Pong>(m)) return;
  LinkEvent ev;
  ev.kind = LinkEvent::Kind::SpectatorMessage;
  ev.peer = e.peer;
  ev.message = std::move(m);
  out.push_back(std::move(ev));
}

void PeerLink::finishHostHandshake(std::vector<LinkEvent>& out) {
  const bool enough = rtt_.count() >= kHandshakeProbes;
  const bool waited = Clock::now() - *candidate_since_ > std::chrono::milliseconds(kHandshakeProbeMs);
  if (!enough && !waited) return;
  Welcome w = config_.welcome;
  w.fighter = 1;
  w.seed = config_.seed;
  w.start_distance = config_.start_distance;
  if (w.input_delay == 0)
    w.input_delay =
        static_cast<std::uint8_t>(neededDelay({rtt_.smoothed(), rtt_.deviation(), config_.plan_ms, config_.frame_ms}));
  sendTo(opponent_, w);
  started_ = true;
  candidate_since_.reset();
  LinkEvent ev;
  ev.kind = LinkEvent::Kind::Started;
  ev.welcome = w;
  ev.hello = opponent_hello_;
  out.push_back(std::move(ev));
}

void PeerLink::onHostMessage(const Message& m, std::vector<LinkEvent>& out) {
  if (const auto* ping = std::get_if<Ping>(&m)) {
    sendTo(opponent_, Pong{ping->sequence, ping->sent_us});
  } else if (const auto* pong = std::get_if<Pong>(&m)) {
    const std::uint64_t now = nowUs();
    if (pong->sent_us <= now) rtt_.add(static_cast<double>(now - pong->sent_us) / 1000.0, static_cast<double>(now) / 1000.0);
  } else if (const auto* hello = std::get_if<Hello>(&m)) {
    opponent_hello_ = *hello;
    LinkEvent ev;
    ev.hello = *hello;
    if (hello->model_hash != config_.model_hash)
      ev.text = "the host's game data differ from ours: its model hash is " + shortHash(hello->model_hash) + ", ours " +
                shortHash(config_.model_hash);
    else
      ev.text = "the host is '" + hello->name + "'";
    out.push_back(std::move(ev));
  } else if (const auto* welcome = std::get_if<Welcome>(&m)) {
    const std::uint8_t seat = config_.role == Role::Spectator ? kSpectatorSeat : 1;
    if (welcome->fighter != seat) {
      leave(ByeCode::ProtocolError, "expected seat " + std::to_string(seat));
      LinkEvent ev;
      ev.kind = LinkEvent::Kind::Failed;
      ev.text = "the host offered seat " + std::to_string(welcome->fighter) + ", not the " +
                (seat == 1 ? std::string("joiner's seat 1") : std::string("spectator's seat"));
      out.push_back(std::move(ev));
      return;
    }
    started_ = true;
    LinkEvent ev;
    ev.kind = LinkEvent::Kind::Started;
    ev.welcome = *welcome;
    ev.hello = opponent_hello_;
    out.push_back(std::move(ev));
  } else if (const auto* refuse = std::get_if<Refuse>(&m)) {
    transport_.disconnect(opponent_);
    closed_ = true;
    LinkEvent ev;
    ev.kind = LinkEvent::Kind::Refused;
    ev.text = refuse->reason;
    out.push_back(std::move(ev));
  } else if (const auto* bye = std::get_if<Bye>(&m)) {
    closed_ = true;
    LinkEvent ev;
    ev.kind = LinkEvent::Kind::Failed;
    ev.text = "the host left before the match began: " + bye->reason;
    out.push_back(std::move(ev));
  }
}

void PeerLink::onDisconnected(const TransportEvent& e, std::vector<LinkEvent>& out) {
  const auto it = conns_.find(e.peer);
  const std::string address = it != conns_.end() ? it->second.address : e.address;
  if (it != conns_.end()) conns_.erase(it);
  if (spectators_.erase(e.peer)) {
    LinkEvent ev;
    ev.kind = LinkEvent::Kind::SpectatorLeft;
    ev.peer = e.peer;
    ev.text = e.reason == DisconnectReason::Timeout ? "it stopped answering" : "it closed the connection";
    out.push_back(std::move(ev));
    return;
  }
  if (e.peer != opponent_) return;
  if (config_.host && !started_) {
    opponent_ = 0;
    candidate_since_.reset();
    rtt_ = RttEstimator{};
    LinkEvent ev;
    ev.text = address + " left during the handshake";
    out.push_back(std::move(ev));
    return;
  }
  closed_ = true;
  if (leaving_) return;
  LinkEvent ev;
  ev.timeout = e.reason == DisconnectReason::Timeout;
  if (!started_) {
    ev.kind = LinkEvent::Kind::Failed;
    ev.text = ev.timeout ? "no answer from " + config_.join.text() + " (is the host running, and its UDP port forwarded?)"
                         : "the host closed the connection";
  } else {
    ev.kind = LinkEvent::Kind::Lost;
    ev.text = ev.timeout ? silenceText() : "the opponent closed the connection without a goodbye";
  }
  out.push_back(std::move(ev));
}

}  // namespace kumite::net
