// The ENet wrapper. ENet hands out peer pointers that it reuses for new connections; the
// Transport names connections by ids it never reuses, so a late event or a stale id can
// never reach the wrong player.

#include "net/transport.h"

#include <algorithm>
#include <arpa/inet.h>
#include <enet/enet.h>
#include <map>
#include <mutex>
#include <type_traits>
#include <unordered_map>
#include <utility>

namespace kumite::net {
namespace {

// Sent with every disconnect this Transport starts, so the other side can tell a closed
// connection from a timed-out one (ENet reports a timeout with data 0).
constexpr enet_uint32 kCloseData = 0x4b4d;  // "KM"

// Events taken from ENet per service() call: a flood of packets cannot keep the caller in
// service() forever; what is left waits for the next call.
constexpr std::size_t kMaxEventsPerService = 4096;

// Claimed datagrams kept between takeDatagrams() calls; a flood beyond it is dropped.
constexpr std::size_t kMaxClaimedDatagrams = 256;

// How many EnetLibrary guards are alive. ENet's own global state needs initializing once;
// this count is the one piece of shared state it takes to do that safely.
struct EnetUsers {
  std::mutex mutex;
  int count = 0;
};

EnetUsers& enetUsers() {
  static EnetUsers users;
  return users;
}

std::string addressText(const ENetAddress& a) {
  char ip[64] = {};
  if (enet_address_get_host_ip(&a, ip, sizeof ip) != 0) return "?:" + std::to_string(a.port);
  return std::string(ip) + ":" + std::to_string(a.port);
}

ENetAddress resolve(const std::string& host, std::uint16_t port) {
  ENetAddress a{};
  if (enet_address_set_host_ip(&a, host.c_str()) != 0 && enet_address_set_host(&a, host.c_str()) != 0)
    throw NetError("cannot resolve host '" + host + "'");
  a.port = port;
  return a;
}

void checkConfig(const TransportConfig& c) {
  if (c.max_peers < 1 || c.max_peers > ENET_PROTOCOL_MAXIMUM_PEER_ID)
    throw std::invalid_argument("TransportConfig::max_peers must be 1 to " + std::to_string(ENET_PROTOCOL_MAXIMUM_PEER_ID));
  if (c.channels < 1) throw std::invalid_argument("TransportConfig::channels must be at least 1");
  if (c.timeout_ms < 1) throw std::invalid_argument("TransportConfig::timeout_ms must be at least 1");
  if (c.max_packet_bytes < 1) throw std::invalid_argument("TransportConfig::max_packet_bytes must be at least 1");
}

}  // namespace

EnetLibrary::EnetLibrary() {
  EnetUsers& u = enetUsers();
  const std::lock_guard lock(u.mutex);
  if (u.count == 0 && enet_initialize() != 0) throw NetError("cannot initialize ENet");
  ++u.count;
}

EnetLibrary::~EnetLibrary() {
  EnetUsers& u = enetUsers();
  const std::lock_guard lock(u.mutex);
  if (--u.count == 0) enet_deinitialize();
}

struct Transport::Impl {
  struct Record {
    ENetPeer* peer = nullptr;
    std::string address;
    bool closing = false;  // disconnect() was called: the end is Closed whatever ENet says
    std::uint64_t bytes_sent = 0;
    std::uint64_t bytes_received = 0;
  };

  EnetLibrary library;  // first member: outlives the host
  TransportConfig config;
  ENetHost* host = nullptr;
  PeerId next_id = 1;
  std::map<PeerId, Record> records;
  std::unordered_map<const ENetPeer*, PeerId> ids;
  TransportTotals totals;                                      // counted up to the last harvest()
  std::function<bool(std::span<const std::uint8_t>)> is_ours;  // claimDatagrams()
  std::vector<Datagram> claimed;

  Impl(const TransportConfig& c, const ENetAddress* bind) : config(c) {
    checkConfig(c);
    host = enet_host_create(bind, c.max_peers, c.channels, 0, 0);
    if (!host) {
      if (bind) {
        const std::string where = c.bind_address + ":" + std::to_string(bind->port);
        throw NetError("cannot listen on " + where + " (address in use or not local?)");
      }
      throw NetError("cannot create an ENet host");
    }
    host->maximumPacketSize = c.max_packet_bytes;
    host->intercept = &Impl::intercept;
    host->maximumWaitingData = std::max<std::size_t>(16 * c.max_packet_bytes, 1 << 20);
  }

  ~Impl() {
    for (auto& [id, r] : records) enet_peer_disconnect_now(r.peer, kCloseData);
    enet_host_destroy(host);
  }

  // ENet calls its intercept hook with the ENetEvent given to enet_host_service, and has no
  // user pointer of its own; service() passes an event inside a ServiceCall, whose first
  // member it is, to find its way back here.
  static int ENET_CALLBACK intercept(ENetHost* host, ENetEvent* event);
  struct ServiceCall {
    ENetEvent event{};
    Impl* impl = nullptr;
  };

  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // ENet's counters are 32-bit and meant to be reset by the user; fold them into ours.
  void harvest() {
    totals.bytes_in += host->totalReceivedData;
    totals.bytes_out += host->totalSentData;
    totals.datagrams_in += host->totalReceivedPackets;
    totals.datagrams_out += host->totalSentPackets;
    host->totalReceivedData = host->totalSentData = 0;
    host->totalReceivedPackets = host->totalSentPackets = 0;
  }

  void configurePeer(ENetPeer* p) const {
    enet_peer_timeout(p, ENET_PEER_TIMEOUT_LIMIT, config.timeout_ms, config.timeout_ms);
    enet_peer_ping_interval(p, config.ping_interval_ms);
  }

  Record* find(PeerId id) {
    const auto it = records.find(id);
    return it == records.end() ? nullptr : &it->second;
  }

  void handle(const ENetEvent& ev, std::vector<TransportEvent>& out) {
    auto it = ids.find(ev.peer);
    switch (ev.type) {
      case ENET_EVENT_TYPE_CONNECT: {
        if (it == ids.end()) {  // someone connected to us
          it = ids.emplace(ev.peer, next_id++).first;
          records[it->second].peer = ev.peer;
        }
        configurePeer(ev.peer);
        Record& r = records[it->second];
        r.address = addressText(ev.peer->address);
        TransportEvent e;
        e.kind = TransportEvent::Kind::Connected;
        e.peer = it->second;
        e.address = r.address;
        out.push_back(std::move(e));
        break;
      }
      case ENET_EVENT_TYPE_RECEIVE: {
        if (it != ids.end()) {
          TransportEvent e;
          e.kind = TransportEvent::Kind::Received;
          e.peer = it->second;
          e.channel = ev.channelID;
          e.bytes.assign(ev.packet->data, ev.packet->data + ev.packet->dataLength);
          records[it->second].bytes_received += ev.packet->dataLength;
          out.push_back(std::move(e));
        }
        enet_packet_destroy(ev.packet);
        break;
      }
      case ENET_EVENT_TYPE_DISCONNECT: {
        if (it == ids.end()) break;
        const PeerId id = it->second;
        TransportEvent e;
        e.kind = TransportEvent::Kind::Disconnected;
        e.peer = id;
        e.reason = records[id].closing || ev.data == kCloseData ? DisconnectReason::Closed : DisconnectReason::Timeout;
        e.address = records[id].address;
        records.erase(id);
        ids.erase(it);
        out.push_back(std::move(e));
        break;
      }
      case ENET_EVENT_TYPE_NONE: break;
    }
  }
};

int ENET_CALLBACK Transport::Impl::intercept(ENetHost* host, ENetEvent* event) {
  if (!event) return 0;
  static_assert(std::is_standard_layout_v<ServiceCall>);
  Impl* self = reinterpret_cast<ServiceCall*>(event)->impl;
  if (!self || self->host != host || !self->is_ours) return 0;
  const std::span<const std::uint8_t> bytes(host->receivedData, host->receivedDataLength);
  if (!self->is_ours(bytes)) return 0;
  if (self->claimed.size() < kMaxClaimedDatagrams)
    self->claimed.push_back({{ntohl(host->receivedAddress.host), host->receivedAddress.port}, {bytes.begin(), bytes.end()}});
  return 1;
}

Transport::Transport(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Transport::Transport(Transport&&) noexcept = default;
Transport& Transport::operator=(Transport&&) noexcept = default;
Transport::~Transport() = default;

Transport Transport::listen(std::uint16_t port, const TransportConfig& config) {
  const EnetLibrary library;  // resolve() needs ENet before Impl exists
  const ENetAddress bind = resolve(config.bind_address, port);
  return Transport(std::make_unique<Impl>(config, &bind));
}

Transport Transport::client(const TransportConfig& config) { return Transport(std::make_unique<Impl>(config, nullptr)); }

PeerId Transport::connect(const Endpoint& to) {
  const ENetAddress a = resolve(to.host, to.port);
  ENetPeer* p = enet_host_connect(impl_->host, &a, impl_->config.channels, 0);
  if (!p) throw NetError("cannot connect to " + to.text() + ": every peer slot is in use");
  impl_->configurePeer(p);
  const PeerId id = impl_->next_id++;
  impl_->ids[p] = id;
  Impl::Record& r = impl_->records[id];
  r.peer = p;
  r.address = addressText(a);
  return id;
}

std::vector<TransportEvent> Transport::service(int timeout_ms) {
  std::vector<TransportEvent> out;
  Impl::ServiceCall call;
  call.impl = impl_.get();
  ENetEvent& ev = call.event;
  int r = enet_host_service(impl_->host, &ev, static_cast<enet_uint32>(std::max(timeout_ms, 0)));
  while (r > 0) {
    impl_->handle(ev, out);
    if (out.size() >= kMaxEventsPerService) break;
    r = enet_host_service(impl_->host, &ev, 0);
  }
  impl_->harvest();
  if (r < 0) throw NetError("ENet: socket error while servicing the connection");
  return out;
}

bool Transport::send(PeerId peer, std::uint8_t channel, std::span<const std::uint8_t> bytes, bool reliable) {
  Impl::Record* r = impl_->find(peer);
  if (!r || r->closing || r->peer->state != ENET_PEER_STATE_CONNECTED || channel >= impl_->config.channels) return false;
  ENetPacket* packet = enet_packet_create(bytes.data(), bytes.size(), reliable ? ENET_PACKET_FLAG_RELIABLE : 0);
  if (!packet) return false;
  if (enet_peer_send(r->peer, channel, packet) != 0) {
    enet_packet_destroy(packet);  // ENet takes ownership only on success
    return false;
  }
  r->bytes_sent += bytes.size();
  return true;
}

void Transport::flush() {
  enet_host_flush(impl_->host);
  impl_->harvest();
}

void Transport::disconnect(PeerId peer) {
  Impl::Record* r = impl_->find(peer);
  if (!r || r->closing) return;
  r->closing = true;
  enet_peer_disconnect_later(r->peer, kCloseData);
}

std::uint16_t Transport::port() const {
  ENetAddress a{};
  if (enet_socket_get_address(impl_->host->socket, &a) != 0) return 0;
  return a.port;
}

std::optional<PeerInfo> Transport::peer(PeerId peer) const {
  const auto it = impl_->records.find(peer);
  if (it == impl_->records.end()) return std::nullopt;
  const ENetPeer* p = it->second.peer;
  PeerInfo info;
  info.address = it->second.address;
  info.connected = p->state == ENET_PEER_STATE_CONNECTED && !it->second.closing;
  info.rtt_ms = p->roundTripTime;
  info.rtt_variance_ms = p->roundTripTimeVariance;
  info.packet_loss = double(p->packetLoss) / double(ENET_PEER_PACKET_LOSS_SCALE);
  info.bytes_sent = it->second.bytes_sent;
  info.bytes_received = it->second.bytes_received;
  return info;
}

std::vector<PeerId> Transport::peers() const {
  std::vector<PeerId> out;
  for (const auto& [id, r] : impl_->records) out.push_back(id);
  return out;
}

bool Transport::sendDatagram(const Datagram& d) {
  ENetAddress to{};
  to.host = htonl(d.peer.ipv4);
  to.port = d.peer.port;
  ENetBuffer buffer{};
  buffer.data = const_cast<std::uint8_t*>(d.bytes.data());  // ENet's buffer type is not const; it only reads
  buffer.dataLength = d.bytes.size();
  return enet_socket_send(impl_->host->socket, &to, &buffer, 1) == static_cast<int>(d.bytes.size());
}

void Transport::claimDatagrams(std::function<bool(std::span<const std::uint8_t>)> is_ours) {
  impl_->is_ours = std::move(is_ours);
}

std::vector<Datagram> Transport::takeDatagrams() { return std::exchange(impl_->claimed, {}); }

TransportTotals Transport::totals() const {
  TransportTotals t = impl_->totals;
  t.bytes_in += impl_->host->totalReceivedData;
  t.bytes_out += impl_->host->totalSentData;
  t.datagrams_in += impl_->host->totalReceivedPackets;
  t.datagrams_out += impl_->host->totalSentPackets;
  return t;
}

}  // namespace kumite::net
