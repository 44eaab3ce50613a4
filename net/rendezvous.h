#pragma once
// How a peer behind a home router becomes reachable, pumped beside its ENet transport:
//   host:   asks the router to forward its port (PortMapper), asks a STUN server for the
//           public address, prints what a friend should type (address and match code), and
//           with a joiner's code (--peer) punches a hole to it until the joiner's ENet
//           connection comes through;
//   joiner: with the host's code and --code-out, learns its own public address by STUN,
//           prints its own code, probes the host until a path opens, then says where ENet
//           should connect.
// Every host answers probes, so a joiner punching to a host that is reachable anyway
// connects after one round trip. Every step has a timeout and a line saying what happened.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "net/endpoint.h"
#include "net/match_code.h"

namespace kumite::net {

class Transport;
class StunQuery;
class HolePunch;
class PortMapper;
struct StunLookup;

/// What a rendezvous does; everything off by default (library users and in-process tests).
struct RendezvousConfig {
  bool host = true;
  bool port_mapping = false;      ///< host: ask the router (UPnP IGD, then NAT-PMP)
  std::string stun_server;        ///< "HOST[:PORT]" to ask for the public address; empty: none
  std::optional<MatchCode> peer;  ///< host: the joiner's code (punch to it); joiner: the host's (punch, then connect)
  std::chrono::milliseconds punch_timeout{120000};
  std::chrono::milliseconds stun_timeout{3000};
  std::uint64_t seed = 0;  ///< transaction ids and probe nonces
  /// Where the lines go that come after the last service() (the mapping's removal, from the
  /// destructor); empty: dropped.
  std::function<void(const std::string&)> late_log;
};

/// What service() reports.
struct RendezvousEvent {
  /// The kind of event.
  enum class Kind : std::uint8_t {
    Log,      ///< a line for the player
    Code,     ///< `text` is this side's match code, now known (also said in a Log line)
    Connect,  ///< joiner: a path to the host is open; connect ENet to `to`
    Failed,   ///< joiner: no path could be opened (`text` says why and what will work)
  };
  Kind kind = Kind::Log;
  std::string text;
  Endpoint to;
};

/// The reachability work of one peer.
class Rendezvous {
 public:
  /// Starts: claims STUN and probe datagrams on `transport`, starts the mapper and the
  /// STUN lookup. `transport` must be the one the match uses (its socket is the one mapped).
  Rendezvous(const RendezvousConfig& config, Transport& transport);
  /// Removes the router mapping (bounded: about two seconds at worst).
  ~Rendezvous();
  Rendezvous(const Rendezvous&) = delete;
  Rendezvous& operator=(const Rendezvous&) = delete;

  /// Call after every transport.service(): handles the claimed datagrams, sends what is due.
  std::vector<RendezvousEvent> service(Transport& transport);
  /// The match's connection is up (`opponent`: its "ip:port"): probing stops; a host whose
  /// punch saw no answer yet says the joiner got through anyway.
  void connected(const std::string& opponent);
  /// This side's match code, once known (empty before).
  const std::string& code() const { return code_; }

 private:
  void serviceStun(Transport& t, std::vector<RendezvousEvent>& out);
  void servicePunch(Transport& t, std::vector<RendezvousEvent>& out);
  void serviceMapper(std::vector<RendezvousEvent>& out);
  void tellFriend(std::vector<RendezvousEvent>& out);
  void fail(std::string text, std::vector<RendezvousEvent>& out);
  static void log(std::vector<RendezvousEvent>& out, std::string text);

  RendezvousConfig config_;
  std::uint16_t port_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::unique_ptr<PortMapper> mapper_;
  std::shared_ptr<StunLookup> lookup_;  // name resolution on a detached thread: DNS can hang for long
  std::unique_ptr<StunQuery> stun_;
  std::unique_ptr<HolePunch> punch_;
  bool greeted_ = false, mapper_done_ = false, stun_done_ = false, told_ = false, opened_ = false, connected_ = false,
       failed_ = false;
  std::optional<bool> symmetric_;  // this side's NAT, as STUN found it
  std::optional<std::uint32_t> stun_ip_;
  std::uint16_t stun_port_ = 0;
  std::string code_;
  std::string late_arrival_;  // host: the joiner got through before any answer to a probe
  std::chrono::steady_clock::time_point next_wait_line_;
};

}  // namespace kumite::net
