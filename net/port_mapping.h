#pragma once
// Asking the home router to forward the host's UDP port: UPnP IGD first (miniupnpc), then
// NAT-PMP (libnatpmp; routers that speak PCP answer it too). All of it runs on a thread of
// its own, so discovery (seconds on a network without such a router) never delays a match:
// the host listens and plays while the mapper works. The lease is renewed at half its time
// and the mapping removed by remove() or the destructor; a process killed outright leaves
// it to expire with its lease, which is why the lease is short.
//
// Every packet this sends goes to the local network (SSDP multicast, the gateway): tests run
// it only inside network namespaces of their own.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "net/datagram.h"

namespace kumite::net {

/// How a mapping is asked for.
struct PortMappingConfig {
  std::uint16_t port = 0;                       ///< the local UDP port; the public one asked for is the same
  std::chrono::seconds lease{1200};             ///< asked-for lifetime; renewed at half of it
  std::chrono::milliseconds discovery{2000};    ///< how long each protocol waits for the router
  bool upnp = true;                             ///< try UPnP IGD
  bool natpmp = true;                           ///< try NAT-PMP
  std::optional<std::uint32_t> natpmp_gateway;  ///< NAT-PMP: this gateway instead of the default route's (tests)
  std::string description = "Kumite";           ///< the mapping's name in the router's table
};

/// Which protocol made the mapping.
enum class MappingProtocol : std::uint8_t { None, Upnp, NatPmp };

/// Where a mapper is.
enum class MappingState : std::uint8_t {
  Working,  ///< asking the router
  Mapped,   ///< the router forwards the port (publicAddress())
  Failed,   ///< no router mapped it (the lines say why)
  Removed,  ///< remove() took the mapping away (or there was none to take)
};

/// One router mapping of one UDP port, for as long as the object lives.
class PortMapper {
 public:
  /// Starts asking on a thread of its own.
  explicit PortMapper(PortMappingConfig config);
  /// remove(), then waits for the thread.
  ~PortMapper();
  PortMapper(const PortMapper&) = delete;
  PortMapper& operator=(const PortMapper&) = delete;

  /// The lines written since the last call, one per outcome ("port mapping: ...").
  std::vector<std::string> takeLines();
  MappingState state() const;
  MappingProtocol protocol() const;
  /// The router's public address and the mapped port (Mapped).
  std::optional<UdpAddress> publicAddress() const;
  /// Takes the mapping off the router now and stops renewing; safe from any thread (a signal
  /// watcher), more than once, and bounded in time (about two seconds at worst).
  void remove();

 private:
  struct Mapping;  // the protocol-specific handle of a mapping made
  void run();
  bool tryUpnp(Mapping& m);
  bool tryNatPmp(Mapping& m);
  bool renew(Mapping& m);
  void unmap(Mapping& m);
  void say(std::string line);
  void set(MappingState s);

  const PortMappingConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  MappingState state_ = MappingState::Working;
  MappingProtocol protocol_ = MappingProtocol::None;
  std::optional<UdpAddress> public_;
  std::vector<std::string> lines_;
  std::mutex join_mutex_;
  std::thread thread_;  // last: starts once everything above exists
};

/// This machine's IPv4 addresses other than loopback, "a.b.c.d" (what a friend on the same
/// network joins).
std::vector<std::string> localAddresses();

}  // namespace kumite::net
