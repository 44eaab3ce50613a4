// The proxy's event loop: ppoll on the listening socket and one upstream socket per client,
// a min-heap of delayed datagrams, and the seeded fault model deciding each datagram's fate.

#include "conditioner.h"

#include <algorithm>
#include <arpa/inet.h>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <netdb.h>
#include <poll.h>
#include <stdexcept>
#include <sys/socket.h>
#include <unistd.h>

namespace kumite::netcond {
namespace {

constexpr double kMaxDelayMs = 60'000;
constexpr std::size_t kMaxDatagram = 65'536;
// Datagrams read from one socket per poll(): a flood on one socket cannot starve the rest.
constexpr int kReadsPerPoll = 256;

std::string errnoText(const std::string& what) { return what + ": " + std::strerror(errno); }

sockaddr_in resolveIpv4(const std::string& host, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) == 1) return a;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || !found) throw std::runtime_error("cannot resolve '" + host + "': " + gai_strerror(rc));
  std::memcpy(&a.sin_addr, &reinterpret_cast<const sockaddr_in*>(found->ai_addr)->sin_addr, sizeof a.sin_addr);
  freeaddrinfo(found);
  return a;
}

std::uint64_t keyOf(const sockaddr_in& a) { return (std::uint64_t{ntohl(a.sin_addr.s_addr)} << 16) | ntohs(a.sin_port); }

int udpSocket() {
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (s < 0) throw std::runtime_error(errnoText("cannot create a UDP socket"));
  // Large buffers: a burst held back by the delay queue is released in one go.
  const int size = 1 << 20;
  setsockopt(s, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
  setsockopt(s, SOL_SOCKET, SO_SNDBUF, &size, sizeof size);
  return s;
}

bool probability(double p) { return p >= 0 && p <= 1; }
bool delay(double ms) { return ms >= 0 && ms <= kMaxDelayMs; }

}  // namespace

std::string Faults::problem() const {
  if (!delay(latency_ms)) return "latency must be 0 to 60000 ms";
  if (!delay(jitter_ms)) return "jitter must be 0 to 60000 ms";
  if (!delay(reorder_delay_ms)) return "reorder delay must be 0 to 60000 ms";
  if (!probability(loss)) return "loss must be a probability in [0, 1]";
  if (!probability(duplicate)) return "duplicate must be a probability in [0, 1]";
  if (!probability(reorder)) return "reorder must be a probability in [0, 1]";
  return {};
}

FaultModel::FaultModel(const Faults& faults) : faults_(faults), streams_{Rng(faults.seed, 0), Rng(faults.seed, 1)} {}

Decision FaultModel::next(Direction direction) {
  Rng& rng = streams_[static_cast<std::size_t>(direction)];
  // Always four draws, so one datagram's fate never shifts the next one's.
  const double u_loss = rng.uniform(), u_jitter = rng.uniform(), u_reorder = rng.uniform(), u_duplicate = rng.uniform();
  Decision d;
  d.drop = u_loss < faults_.loss;
  if (d.drop) return d;
  double ms = std::max(0.0, faults_.latency_ms + faults_.jitter_ms * (2 * u_jitter - 1));
  d.reorder = u_reorder < faults_.reorder;
  if (d.reorder) ms += faults_.reorder_delay_ms;
  d.duplicate = u_duplicate < faults_.duplicate;
  d.delay_us = std::llround(ms * 1000);
  return d;
}

double ProxyStats::meanDelayMs() const {
  const std::uint64_t n = to_server.out + to_client.out;
  return n ? (to_server.delay_sum_ms + to_client.delay_sum_ms) / double(n) : 0.0;
}

Conditioner::Conditioner(const ProxyConfig& config)
    : config_(config), faults_(config.faults), last_sweep_(Clock::now()), buffer_(kMaxDatagram) {
  if (const std::string p = config.faults.problem(); !p.empty()) throw std::invalid_argument(p);
  if (config.forward_port == 0) throw std::invalid_argument("the forward port must be 1 to 65535");
  target_ = resolveIpv4(config.forward_host, config.forward_port);
  const sockaddr_in local = resolveIpv4(config.listen_address, config.listen_port);
  listen_socket_ = udpSocket();
  if (::bind(listen_socket_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const std::string reason = errnoText("cannot listen on " + config.listen_address + ":" + std::to_string(config.listen_port));
    ::close(listen_socket_);
    throw std::runtime_error(reason);
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  getsockname(listen_socket_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = ntohs(bound.sin_port);
}

Conditioner::~Conditioner() {
  for (auto& [key, c] : clients_) ::close(c.socket);
  ::close(listen_socket_);
}

void Conditioner::schedule(Direction d, std::uint64_t client, std::vector<std::uint8_t> bytes, Clock::time_point now) {
  FlowStats& f = flow(d);
  ++f.in;
  const Decision decision = faults_.next(d);  // drawn in a blackout too: later decisions stay the same
  if (blackout_) {
    ++f.blacked_out;
    return;
  }
  if (decision.drop) {
    ++f.dropped;
    return;
  }
  f.reordered += decision.reorder;
  f.duplicated += decision.duplicate;
  const int copies = decision.duplicate ? 2 : 1;
  clients_[client].pending += static_cast<std::size_t>(copies);
  const auto due = now + std::chrono::microseconds(decision.delay_us);
  for (int i = 0; i < copies; ++i) {
    // NOLINTNEXTLINE(bugprone-use-after-move): only the last copy moves the bytes.
    queue_.push_back({due, next_order_++, d, client, now, i + 1 < copies ? bytes : std::move(bytes)});
    std::push_heap(queue_.begin(), queue_.end(), std::greater<>());
  }
}

void Conditioner::receiveFromClients(Clock::time_point now) {
  for (int i = 0; i < kReadsPerPoll; ++i) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(listen_socket_, buffer_.data(), buffer_.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) return;  // EAGAIN: drained (other errors: nothing to forward either)
    const std::uint64_t key = keyOf(from);
    auto it = clients_.find(key);
    if (it == clients_.end()) {
      if (clients_.size() >= config_.max_clients) {
        ++stats_.refused_clients;
        continue;
      }
      Client c;
      c.socket = udpSocket();
      if (::connect(c.socket, reinterpret_cast<const sockaddr*>(&target_), sizeof target_) != 0) {
        ::close(c.socket);
        ++stats_.to_server.failed;
        continue;
      }
      c.address = from;
      it = clients_.emplace(key, c).first;
      ++stats_.clients;
    }
    it->second.last_active = now;
    schedule(Direction::ToServer, key, std::vector<std::uint8_t>(buffer_.begin(), buffer_.begin() + n), now);
  }
}

void Conditioner::receiveFromServer(std::uint64_t key, Client& c, Clock::time_point now) {
  for (int i = 0; i < kReadsPerPoll; ++i) {
    const ssize_t n = ::recv(c.socket, buffer_.data(), buffer_.size(), 0);
    if (n < 0) {
      if (errno == ECONNREFUSED) continue;  // the target's port was closed for an earlier datagram
      return;
    }
    c.last_active = now;
    schedule(Direction::ToClient, key, std::vector<std::uint8_t>(buffer_.begin(), buffer_.begin() + n), now);
  }
}

void Conditioner::sendDue(Clock::time_point now) {
  while (!queue_.empty() && queue_.front().due <= now) {
    std::pop_heap(queue_.begin(), queue_.end(), std::greater<>());
    const Pending p = std::move(queue_.back());
    queue_.pop_back();
    FlowStats& f = flow(p.direction);
    const auto it = clients_.find(p.client);
    if (it == clients_.end()) {
      ++f.failed;
      continue;
    }
    Client& c = it->second;
    --c.pending;
    c.last_active = now;
    if (blackout_) {  // on its way when the path went dark: lost too
      ++f.blacked_out;
      continue;
    }
    const auto* to = reinterpret_cast<const sockaddr*>(&c.address);
    const ssize_t sent = p.direction == Direction::ToServer
                             ? ::send(c.socket, p.bytes.data(), p.bytes.size(), 0)
                             : ::sendto(listen_socket_, p.bytes.data(), p.bytes.size(), 0, to, sizeof c.address);
    if (sent != static_cast<ssize_t>(p.bytes.size())) {
      ++f.failed;
      continue;
    }
    ++f.out;
    f.delay_sum_ms += std::chrono::duration<double, std::milli>(Clock::now() - p.arrived).count();
  }
}

void Conditioner::forgetIdle(Clock::time_point now) {
  if (now - last_sweep_ < std::chrono::seconds(1)) return;
  last_sweep_ = now;
  const auto idle = std::chrono::duration<double>(config_.client_idle_s);
  for (auto it = clients_.begin(); it != clients_.end();) {
    if (it->second.pending == 0 && now - it->second.last_active > idle) {
      ::close(it->second.socket);
      it = clients_.erase(it);
    } else {
      ++it;
    }
  }
}

bool Conditioner::poll(int timeout_ms, int wake_fd) {
  std::vector<pollfd> fds;
  std::vector<std::uint64_t> keys;
  fds.push_back({listen_socket_, POLLIN, 0});
  for (const auto& [key, c] : clients_) {
    fds.push_back({c.socket, POLLIN, 0});
    keys.push_back(key);
  }
  if (wake_fd >= 0) fds.push_back({wake_fd, POLLIN, 0});

  auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::milliseconds(std::max(timeout_ms, 0)));
  if (!queue_.empty()) wait = std::min(wait, std::max(std::chrono::nanoseconds(0), queue_.front().due - Clock::now()));
  const timespec ts{static_cast<time_t>(wait.count() / 1'000'000'000), static_cast<long>(wait.count() % 1'000'000'000)};
  const int ready = ::ppoll(fds.data(), fds.size(), &ts, nullptr);
  if (ready < 0 && errno != EINTR) throw std::runtime_error(errnoText("poll failed"));

  Clock::time_point now = Clock::now();
  if (ready > 0) {
    if (fds[0].revents) receiveFromClients(now);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (!fds[i + 1].revents) continue;
      const auto it = clients_.find(keys[i]);
      if (it != clients_.end()) receiveFromServer(keys[i], it->second, now);
    }
  }
  sendDue(Clock::now());
  forgetIdle(now);
  return ready > 0 && wake_fd >= 0 && fds.back().revents != 0;
}

ProxyStats Conditioner::stats() const {
  ProxyStats s = stats_;
  for (const Pending& p : queue_) ++(p.direction == Direction::ToServer ? s.to_server : s.to_client).queued;
  return s;
}

}  // namespace kumite::netcond
