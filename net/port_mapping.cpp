#include "net/port_mapping.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <miniupnpc/miniupnpc.h>
#include <miniupnpc/upnpcommands.h>
#include <miniupnpc/upnperrors.h>
#define ENABLE_STRNATPMPERR  // Debian builds libnatpmp with it; the header hides the declaration without it
#include <cstring>
#include <natpmp.h>
#include <netinet/in.h>
#include <sys/select.h>
#include <utility>

#include "net/match_code.h"

namespace kumite::net {
namespace {

using Clock = std::chrono::steady_clock;

// UPnP error 725: the router keeps only mappings without a lease (IGD v1 routers).
constexpr int kOnlyPermanentLeases = 725;

std::string seconds(std::chrono::milliseconds ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", static_cast<double>(ms.count()) / 1000.0);
  return buf;
}

std::string leaseText(std::chrono::seconds lease) {
  if (lease.count() == 0) return "permanent (the router keeps no leases): removed when kumite exits";
  return "lease " + std::to_string(lease.count() / 60) + " min, renewed every " + std::to_string(lease.count() / 120) + " min";
}

// One NAT-PMP exchange: sends with `send` and waits up to `wait` for the answer, following
// libnatpmp's resend schedule. NATPMP_TRYAGAIN when the time ran out.
template <class Send>
int natpmpExchange(natpmp_t& p, Send send, std::chrono::milliseconds wait, natpmpresp_t& resp) {
  int r = send();
  if (r < 0) return r;
  const auto deadline = Clock::now() + wait;
  do {
    timeval tv{};
    getnatpmprequesttimeout(&p, &tv);
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
    if (left.count() <= 0) return NATPMP_TRYAGAIN;
    const long long tv_us = static_cast<long long>(tv.tv_sec) * 1000000 + tv.tv_usec;
    const long long us = std::min<long long>(std::max<long long>(tv_us, 1000), left.count());
    tv.tv_sec = static_cast<time_t>(us / 1000000);
    tv.tv_usec = static_cast<suseconds_t>(us % 1000000);
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(p.s, &fds);
    select(p.s + 1, &fds, nullptr, nullptr, &tv);
    r = readnatpmpresponseorretry(&p, &resp);
  } while (r == NATPMP_TRYAGAIN);
  return r;
}

}  // namespace

struct PortMapper::Mapping {
  MappingProtocol protocol = MappingProtocol::None;
  std::chrono::seconds lease{0};
  // UPnP
  UPNPUrls urls{};
  IGDdatas igd{};
  bool have_urls = false;
  std::string lan_address;
  // NAT-PMP
  natpmp_t natpmp{};
  bool have_natpmp = false;

  ~Mapping() {
    if (have_urls) FreeUPNPUrls(&urls);
    if (have_natpmp) closenatpmp(&natpmp);
  }
};

PortMapper::PortMapper(PortMappingConfig config) : config_(std::move(config)), thread_([this] { run(); }) {}

PortMapper::~PortMapper() { remove(); }

void PortMapper::say(std::string line) {
  const std::lock_guard lock(mutex_);
  lines_.push_back("port mapping: " + std::move(line));
}

void PortMapper::set(MappingState s) {
  const std::lock_guard lock(mutex_);
  state_ = s;
}

std::vector<std::string> PortMapper::takeLines() {
  const std::lock_guard lock(mutex_);
  return std::exchange(lines_, {});
}

MappingState PortMapper::state() const {
  const std::lock_guard lock(mutex_);
  return state_;
}

MappingProtocol PortMapper::protocol() const {
  const std::lock_guard lock(mutex_);
  return protocol_;
}

std::optional<UdpAddress> PortMapper::publicAddress() const {
  const std::lock_guard lock(mutex_);
  return public_;
}

void PortMapper::remove() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  const std::lock_guard join(join_mutex_);
  if (thread_.joinable()) thread_.join();
}

void PortMapper::run() {
  Mapping m;
  bool mapped = false;
  std::string why;
  if (config_.upnp) mapped = tryUpnp(m);
  const auto stopped = [&] {
    const std::lock_guard lock(mutex_);
    return stop_;
  };
  if (!mapped && config_.natpmp && !stopped()) mapped = tryNatPmp(m);
  if (!mapped) {
    if (!config_.upnp && !config_.natpmp) say("off");
    set(MappingState::Failed);
    return;
  }
  {
    const std::lock_guard lock(mutex_);
    state_ = MappingState::Mapped;
    protocol_ = m.protocol;
  }
  // Renew at half the lease until told to stop; a permanent mapping only waits.
  std::unique_lock lock(mutex_);
  while (!stop_) {
    if (m.lease.count() == 0) {
      wake_.wait(lock, [&] { return stop_; });
      break;
    }
    if (wake_.wait_for(lock, m.lease / 2, [&] { return stop_; })) break;
    lock.unlock();
    const bool ok = renew(m);
    lock.lock();
    if (!ok) {
      state_ = MappingState::Failed;
      public_.reset();
      return;
    }
  }
  lock.unlock();
  unmap(m);
  set(MappingState::Removed);
}

bool PortMapper::tryUpnp(Mapping& m) {
  const auto start = Clock::now();
  int error = 0;
  UPNPDev* devices =
      upnpDiscover(static_cast<int>(config_.discovery.count()), nullptr, nullptr, UPNP_LOCAL_PORT_ANY, 0, 2, &error);
  if (!devices) {
    say("UPnP: no router answered in " + seconds(config_.discovery) + (config_.natpmp ? "; trying NAT-PMP" : ""));
    return false;
  }
  char lan[64] = {};
  const int igd = UPNP_GetValidIGD(devices, &m.urls, &m.igd, lan, sizeof lan);
  freeUPNPDevlist(devices);
  if (igd == 0) {
    say("UPnP: devices answered but none is an internet gateway" + std::string(config_.natpmp ? "; trying NAT-PMP" : ""));
    return false;
  }
  m.have_urls = true;
  if (igd != 1) {
    say("UPnP: the router says it is not connected to the internet" + std::string(config_.natpmp ? "; trying NAT-PMP" : ""));
    return false;
  }
  m.lan_address = lan;
  char external[40] = {};
  if (UPNP_GetExternalIPAddress(m.urls.controlURL, m.igd.first.servicetype, external) != 0 || !parseIpv4(external)) {
    say("UPnP: the router did not tell its public address" + std::string(config_.natpmp ? "; trying NAT-PMP" : ""));
    return false;
  }
  const std::string port = std::to_string(config_.port);
  m.lease = config_.lease;
  std::string lease = std::to_string(m.lease.count());
  int r = UPNP_AddPortMapping(m.urls.controlURL, m.igd.first.servicetype, port.c_str(), port.c_str(), lan,
                              config_.description.c_str(), "UDP", nullptr, lease.c_str());
  if (r == kOnlyPermanentLeases) {
    m.lease = std::chrono::seconds{0};
    r = UPNP_AddPortMapping(m.urls.controlURL, m.igd.first.servicetype, port.c_str(), port.c_str(), lan,
                            config_.description.c_str(), "UDP", nullptr, "0");
  }
  if (r != 0) {
    say("UPnP: the router refused to forward UDP " + port + ": " + strupnperror(r) + " (error " + std::to_string(r) + ")" +
        (config_.natpmp ? "; trying NAT-PMP" : ""));
    return false;
  }
  m.protocol = MappingProtocol::Upnp;
  const UdpAddress pub{*parseIpv4(external), config_.port};
  {
    const std::lock_guard lock(mutex_);
    public_ = pub;
  }
  const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  std::string line = "UPnP: the router forwards UDP " + pub.text() + " to " + std::string(lan) + ":" + port + " (" +
                     leaseText(m.lease) + "; took " + seconds(took) + ")";
  if (isPrivate(pub.ipv4))
    line +=
        "; but the router's own outside address is not public: another NAT is beyond it (the provider's), so the mapping"
        " alone will not let a friend in";
  say(std::move(line));
  return true;
}

bool PortMapper::tryNatPmp(Mapping& m) {
  const auto start = Clock::now();
  const int forced = config_.natpmp_gateway ? 1 : 0;
  const in_addr_t gateway = config_.natpmp_gateway ? htonl(*config_.natpmp_gateway) : 0;
  if (initnatpmp(&m.natpmp, forced, gateway) < 0) {
    say("NAT-PMP: no default gateway to ask");
    return false;
  }
  m.have_natpmp = true;
  in_addr gw{};
  gw.s_addr = m.natpmp.gateway;
  const std::string gateway_text = inet_ntoa(gw);
  natpmpresp_t resp{};
  int r = natpmpExchange(
      m.natpmp, [&] { return sendpublicaddressrequest(&m.natpmp); }, config_.discovery, resp);
  if (r < 0) {
    say("NAT-PMP: gateway " + gateway_text +
        (r == NATPMP_TRYAGAIN ? " did not answer in " + seconds(config_.discovery) : std::string(" failed: ") + strnatpmperr(r)));
    return false;
  }
  const std::uint32_t external = ntohl(resp.pnu.publicaddress.addr.s_addr);
  const auto lease = static_cast<std::uint32_t>(config_.lease.count());
  r = natpmpExchange(
      m.natpmp, [&] { return sendnewportmappingrequest(&m.natpmp, NATPMP_PROTOCOL_UDP, config_.port, config_.port, lease); },
      config_.discovery, resp);
  if (r < 0) {
    say("NAT-PMP: gateway " + gateway_text + " refused to forward UDP " + std::to_string(config_.port) + ": " +
        (r == NATPMP_TRYAGAIN ? "no answer in " + seconds(config_.discovery) : std::string(strnatpmperr(r))));
    return false;
  }
  m.protocol = MappingProtocol::NatPmp;
  m.lease = std::chrono::seconds{resp.pnu.newportmapping.lifetime};
  const UdpAddress pub{external, resp.pnu.newportmapping.mappedpublicport};
  {
    const std::lock_guard lock(mutex_);
    public_ = pub;
  }
  const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  std::string line = "NAT-PMP: gateway " + gateway_text + " forwards UDP " + pub.text() + " to this machine's port " +
                     std::to_string(config_.port) + " (" + leaseText(m.lease) + "; took " + seconds(took) + ")";
  if (isPrivate(pub.ipv4))
    line +=
        "; but the gateway's outside address is not public: another NAT is beyond it, so the mapping alone will not let a friend "
        "in";
  say(std::move(line));
  return true;
}

bool PortMapper::renew(Mapping& m) {
  const std::string port = std::to_string(config_.port);
  if (m.protocol == MappingProtocol::Upnp) {
    const std::string lease = std::to_string(m.lease.count());
    const int r = UPNP_AddPortMapping(m.urls.controlURL, m.igd.first.servicetype, port.c_str(), port.c_str(),
                                      m.lan_address.c_str(), config_.description.c_str(), "UDP", nullptr, lease.c_str());
    if (r != 0) {
      say("UPnP: renewing the lease failed: " + std::string(strupnperror(r)) + "; a friend may not get in any more");
      return false;
    }
    return true;
  }
  natpmpresp_t resp{};
  const auto lease = static_cast<std::uint32_t>(m.lease.count());
  const int r = natpmpExchange(
      m.natpmp, [&] { return sendnewportmappingrequest(&m.natpmp, NATPMP_PROTOCOL_UDP, config_.port, config_.port, lease); },
      config_.discovery, resp);
  if (r < 0) {
    say("NAT-PMP: renewing the lease failed (" + std::string(r == NATPMP_TRYAGAIN ? "no answer" : strnatpmperr(r)) +
        "); a friend may not get in any more");
    return false;
  }
  return true;
}

void PortMapper::unmap(Mapping& m) {
  const std::string port = std::to_string(config_.port);
  if (m.protocol == MappingProtocol::Upnp) {
    const int r = UPNP_DeletePortMapping(m.urls.controlURL, m.igd.first.servicetype, port.c_str(), "UDP", nullptr);
    say(r == 0 ? "UPnP: removed the forwarding of UDP " + port
               : "UPnP: could not remove the forwarding of UDP " + port + ": " + strupnperror(r) +
                     (m.lease.count() ? " (it expires with its lease)" : ""));
    return;
  }
  natpmpresp_t resp{};
  // A lifetime of 0 deletes the mapping (RFC 6886, 3.4); bounded to a second at exit.
  const int r = natpmpExchange(
      m.natpmp, [&] { return sendnewportmappingrequest(&m.natpmp, NATPMP_PROTOCOL_UDP, config_.port, 0, 0); },
      std::chrono::milliseconds{1000}, resp);
  say(r >= 0 ? "NAT-PMP: removed the forwarding of UDP " + port
             : "NAT-PMP: the gateway did not confirm removing UDP " + port + " (it expires with its lease)");
}

std::vector<std::string> localAddresses() {
  std::vector<std::string> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (const ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    sockaddr_in a{};
    std::memcpy(&a, i->ifa_addr, sizeof a);
    const std::uint32_t ip = ntohl(a.sin_addr.s_addr);
    if (isLoopback(ip)) continue;
    out.push_back(ipv4Text(ip));
  }
  freeifaddrs(list);
  return out;
}

}  // namespace kumite::net
