#include "net/rendezvous.h"

#include <cstring>
#include <mutex>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <thread>
#include <utility>

#include "net/hole_punch.h"
#include "net/port_mapping.h"
#include "net/stun.h"
#include "net/transport.h"

namespace kumite::net {

using Clock = std::chrono::steady_clock;

// The STUN server's name resolved on a thread of its own: getaddrinfo may take the resolver's
// whole timeout, and the match must not wait for it (nor the program's exit: the thread is
// detached and this state shared with it).
struct StunLookup {
  std::mutex mutex;
  bool done = false;
  std::optional<std::uint32_t> ipv4;
  std::string problem;
};

namespace {

std::shared_ptr<StunLookup> startLookup(const std::string& host) {
  auto lookup = std::make_shared<StunLookup>();
  if (const auto ip = parseIpv4(host)) {
    lookup->done = true;
    lookup->ipv4 = ip;
    return lookup;
  }
  std::thread([lookup, host] {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    const int r = getaddrinfo(host.c_str(), nullptr, &hints, &found);
    const std::lock_guard lock(lookup->mutex);
    if (r == 0 && found) {
      sockaddr_in a{};
      std::memcpy(&a, found->ai_addr, sizeof a);
      lookup->ipv4 = ntohl(a.sin_addr.s_addr);
    } else {
      lookup->problem = "cannot resolve STUN server '" + host + "': " + gai_strerror(r);
    }
    if (found) freeaddrinfo(found);
    lookup->done = true;
  }).detach();
  return lookup;
}

bool isRendezvousDatagram(std::span<const std::uint8_t> b) { return decodeProbe(b).has_value() || looksLikeStun(b); }

std::string whatWillWork(std::uint16_t port) {
  return "What will work: one of you lets the router forward a UDP port (turn on UPnP in its settings, or forward UDP " +
         std::to_string(port) + " by hand: README, \"Playing over the internet\"), and the other joins that address.";
}

long secondsOf(std::chrono::milliseconds ms) { return static_cast<long>((ms.count() + 999) / 1000); }

}  // namespace

Rendezvous::Rendezvous(const RendezvousConfig& config, Transport& transport)
    : config_(config), port_(transport.port()), start_(Clock::now()), next_wait_line_(start_ + std::chrono::seconds(15)) {
  transport.claimDatagrams(isRendezvousDatagram);
  if (config_.host && config_.port_mapping) {
    PortMappingConfig m;
    m.port = port_;
    mapper_ = std::make_unique<PortMapper>(m);
  }
  if (!config_.stun_server.empty()) {
    const Endpoint e = parseEndpoint(config_.stun_server, kStunPort);
    stun_port_ = e.port;
    lookup_ = startLookup(e.host);
  }
  if (config_.peer) {
    punch_ = std::make_unique<HolePunch>(UdpAddress{config_.peer->ipv4, config_.peer->port}, config_.seed ^ 0x5bd1e995u, start_,
                                         PunchTiming{std::chrono::milliseconds(100), config_.punch_timeout});
    punch_->keepProbing(config_.host);  // the host's NAT must keep seeing traffic until the joiner's connection arrives
  }
}

Rendezvous::~Rendezvous() {
  if (!mapper_) return;
  mapper_->remove();
  for (const std::string& line : mapper_->takeLines())
    if (config_.late_log) config_.late_log(line);
}

void Rendezvous::log(std::vector<RendezvousEvent>& out, std::string text) {
  RendezvousEvent e;
  e.text = std::move(text);
  out.push_back(std::move(e));
}

void Rendezvous::fail(std::string text, std::vector<RendezvousEvent>& out) {
  failed_ = true;
  punch_.reset();
  RendezvousEvent e;
  e.kind = RendezvousEvent::Kind::Failed;
  e.text = std::move(text);
  out.push_back(std::move(e));
}

void Rendezvous::connected(const std::string& opponent) {
  if (connected_) return;
  connected_ = true;
  if (punch_ && config_.host && !opened_)
    late_arrival_ = "hole punching: the joiner got through from " + opponent + " after " + std::to_string(punch_->probesSent()) +
                    " probes (its answers to them were lost on the way)";
  punch_.reset();
}

std::vector<RendezvousEvent> Rendezvous::service(Transport& t) {
  std::vector<RendezvousEvent> out;
  const auto now = Clock::now();
  if (port_ == 0) port_ = t.port();
  std::vector<Datagram> replies;
  for (const Datagram& d : t.takeDatagrams()) {
    if (stun_ && stun_->onDatagram(d, now)) continue;
    if (punch_ && punch_->onDatagram(d, now, replies)) continue;
    if (const auto answer = answerProbe(d)) replies.push_back(*answer);
  }
  for (const Datagram& d : replies) t.sendDatagram(d);
  if (!late_arrival_.empty()) log(out, std::exchange(late_arrival_, {}));
  if (config_.host && !greeted_ && (mapper_ || lookup_)) {
    greeted_ = true;
    std::string lan;
    for (const std::string& a : localAddresses())
      lan += (lan.empty() ? "kumite join " : "  or  kumite join ") + a + ":" + std::to_string(port_);
    if (!lan.empty()) log(out, "on the same network:  " + lan);
  }
  if (failed_) return out;
  serviceMapper(out);
  serviceStun(t, out);
  if (!failed_) servicePunch(t, out);
  // With mapping and STUN both off the player chose to know their address already.
  if (config_.host && !told_ && (mapper_ || lookup_) && (!mapper_ || mapper_done_) && (!lookup_ || stun_done_)) tellFriend(out);
  return out;
}

void Rendezvous::serviceMapper(std::vector<RendezvousEvent>& out) {
  if (!mapper_) return;
  for (std::string& line : mapper_->takeLines()) log(out, std::move(line));
  if (!mapper_done_ && mapper_->state() != MappingState::Working) mapper_done_ = true;
}

void Rendezvous::serviceStun(Transport& t, std::vector<RendezvousEvent>& out) {
  if (!lookup_ || stun_done_) return;
  const auto now = Clock::now();
  if (!stun_) {
    const std::lock_guard lock(lookup_->mutex);
    if (!lookup_->done) {
      if (now - start_ < config_.stun_timeout) return;
      lookup_->problem = "the STUN server's name did not resolve in " + std::to_string(secondsOf(config_.stun_timeout)) + " s";
    }
    if (!lookup_->ipv4) {
      stun_done_ = true;
      log(out, "STUN: " + lookup_->problem);
    } else {
      stun_ = std::make_unique<StunQuery>(UdpAddress{*lookup_->ipv4, stun_port_}, config_.seed, now,
                                          StunTiming{std::chrono::milliseconds(250), config_.stun_timeout});
    }
  }
  if (stun_) {
    for (const Datagram& d : stun_->poll(now)) t.sendDatagram(d);
    if (stun_->state() == StunQuery::State::Asking) return;
    stun_done_ = true;
    log(out, "STUN: " + stun_->outcome());
    if (stun_->state() == StunQuery::State::Done) {
      stun_ip_ = stun_->mapped().ipv4;
      symmetric_ = stun_->symmetric();
    }
  }
  if (!stun_done_) return;
  if (config_.peer && symmetric_.value_or(false) && config_.peer->symmetric) {
    fail(
        "both NATs give every destination its own port (symmetric NAT: this side's STUN test and the other side's code say so), "
        "so hole punching cannot open a path between them. " +
            whatWillWork(config_.host ? port_ : config_.peer->port),
        out);
    return;
  }
  if (!config_.host) {
    if (!stun_ip_) {
      fail("cannot learn this side's public address, so there is no code to send the host: " +
               std::string(stun_ ? stun_->outcome() : "no STUN answer") +
               " (--code-out needs a STUN server that answers: --stun HOST[:PORT])",
           out);
      return;
    }
    code_ = formatMatchCode({CodeSide::Joiner, symmetric_.value_or(false), *stun_ip_, stun_->mapped().port});
    RendezvousEvent e;
    e.kind = RendezvousEvent::Kind::Code;
    e.text = code_;
    out.push_back(e);
    log(out, "your match code: " + code_ + "  -- send it to the host, who then runs:  kumite host --peer " + code_ +
                 "  (this side waits up to " + std::to_string(secondsOf(config_.punch_timeout)) + " s)");
  }
}

void Rendezvous::servicePunch(Transport& t, std::vector<RendezvousEvent>& out) {
  if (!punch_) return;
  const auto now = Clock::now();
  for (const Datagram& d : punch_->poll(now)) t.sendDatagram(d);
  const std::string who = config_.host ? "the joiner" : "the host";
  if (!opened_ && punch_->state() == HolePunch::State::Open) {
    opened_ = true;
    char rtt[32];
    std::snprintf(rtt, sizeof rtt, "%.1f ms", punch_->rttMs());
    log(out, "hole punching: path open from local UDP port " + std::to_string(t.port()) + " to " + who + " at " +
                 punch_->path().text() + ", round trip " + rtt + " (after " + std::to_string(punch_->probesSent()) + " probes)");
    if (!config_.host) {
      RendezvousEvent e;
      e.kind = RendezvousEvent::Kind::Connect;
      e.to = {ipv4Text(punch_->path().ipv4), punch_->path().port};
      out.push_back(e);
      punch_.reset();
    }
    return;
  }
  if (punch_->state() == HolePunch::State::Failed) {
    const UdpAddress to = punch_->path();
    const bool heard = punch_->heardFromPeer();
    fail("hole punching: no path to " + who + " at " + to.text() + " after " + std::to_string(secondsOf(config_.punch_timeout)) +
             " s (" + std::to_string(punch_->probesSent()) + " probes, none answered" +
             (heard ? "; its probes did arrive, so its NAT lets nothing back in" : "") + "). Either " + who +
             " is not running yet" + (config_.host ? "" : " (the host must run: kumite host --peer " + code_ + ")") +
             ", or both routers give every destination its own port (symmetric NAT), which hole punching cannot get through. " +
             whatWillWork(config_.host ? port_ : config_.peer->port),
         out);
    return;
  }
  if (punch_->state() == HolePunch::State::Probing && now >= next_wait_line_) {
    next_wait_line_ = now + std::chrono::seconds(15);
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(config_.punch_timeout - (now - start_));
    log(out, "hole punching: still probing " + who + " at " + punch_->path().text() + " (" + std::to_string(secondsOf(left)) +
                 " s left)");
  }
}

void Rendezvous::tellFriend(std::vector<RendezvousEvent>& out) {
  told_ = true;
  const std::string port = std::to_string(port_);
  const std::optional<UdpAddress> mapped =
      mapper_ && mapper_->state() == MappingState::Mapped ? mapper_->publicAddress() : std::optional<UdpAddress>{};
  const bool mapped_public = mapped && !isPrivate(mapped->ipv4) && (!stun_ip_ || *stun_ip_ == mapped->ipv4);
  if (mapped && !mapped_public && stun_ip_)
    log(out, "the router's public address " + ipv4Text(mapped->ipv4) + " is not the one the internet sees (" +
                 ipv4Text(*stun_ip_) + "): the provider's NAT is in between, so the router's mapping cannot let a friend in");
  if (mapped_public) {
    code_ = formatMatchCode({CodeSide::Host, false, mapped->ipv4, mapped->port});
    log(out, "tell your friend:  kumite join " + mapped->text() + "   or   kumite join " + code_);
  } else if (stun_ip_) {
    code_ = formatMatchCode({CodeSide::Host, symmetric_.value_or(false), *stun_ip_, stun_->mapped().port});
    if (!config_.peer)
      log(out, "no router forwards UDP " + port +
                   ", so a friend elsewhere cannot join directly. Tell your friend to run:  kumite join " + code_ +
                   " --code-out  and to send you the code it prints; then run:  kumite host --peer THEIR-CODE");
  } else {
    log(out, "no public address known (no router mapping" + std::string(lookup_ ? ", no STUN answer" : ", STUN off") +
                 "): a friend elsewhere can join only if UDP " + port +
                 " is forwarded to this machine by hand, at your public address (README, \"Playing over the internet\")");
    return;
  }
  RendezvousEvent e;
  e.kind = RendezvousEvent::Kind::Code;
  e.text = code_;
  out.push_back(e);
}

}  // namespace kumite::net
