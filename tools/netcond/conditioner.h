#pragma once
// A network conditioner for tests: a UDP proxy that delays, drops, duplicates and reorders
// datagrams. It works on raw datagrams, below ENet's reliability layer, so ENet sees the
// faults a real internet path would give it. Clients send to the proxy's port; each client
// address gets its own upstream socket to the target, so replies go back to the right client.
//
// Fault decisions are seeded and deterministic: the n-th datagram in a direction always gets
// the same decision for the same seed and faults (4 numbers are drawn per datagram, whatever
// is decided). Delays are per datagram: latency ± uniform jitter, plus reorder_delay_ms for a
// datagram chosen for reordering. Jitter alone may reorder too, as it does on a real path.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <netinet/in.h>
#include <string>
#include <vector>

#include "kumite/control/rng.h"

namespace kumite::netcond {

/// What the proxy does to datagrams (the same in both directions).
struct Faults {
  double latency_ms = 0;         ///< added to every datagram
  double jitter_ms = 0;          ///< uniform in [-jitter, +jitter] on top of latency; total never below 0
  double loss = 0;               ///< probability that a datagram is dropped
  double duplicate = 0;          ///< probability that a datagram is sent twice (both copies at once)
  double reorder = 0;            ///< probability that a datagram is held back by reorder_delay_ms
  double reorder_delay_ms = 20;  ///< extra delay of a reordered datagram
  std::uint64_t seed = 1;

  /// Why these faults are invalid (probabilities outside [0, 1], negative or huge delays),
  /// or empty when they are fine.
  std::string problem() const;
};

/// Which way a datagram goes.
enum class Direction : std::uint8_t { ToServer = 0, ToClient = 1 };

/// What happens to one datagram.
struct Decision {
  bool drop = false;
  bool duplicate = false;
  bool reorder = false;
  std::int64_t delay_us = 0;  ///< when not dropped: time until it is sent on

  friend bool operator==(const Decision&, const Decision&) = default;
};

/// The seeded fault decisions, one independent stream per direction.
class FaultModel {
 public:
  /// Decisions for `faults` (assumed valid).
  explicit FaultModel(const Faults& faults);
  /// The decision for the next datagram going `direction`.
  Decision next(Direction direction);

 private:
  Faults faults_;
  std::array<Rng, 2> streams_;  // one named stream per direction: Rng(seed, direction)
};

/// Counts of one direction.
struct FlowStats {
  std::uint64_t in = 0;   ///< datagrams received
  std::uint64_t out = 0;  ///< datagrams sent on (duplicates included)
  std::uint64_t dropped = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t failed = 0;       ///< could not be sent (socket error, client forgotten)
  std::uint64_t blacked_out = 0;  ///< dropped by a blackout (arriving or due during one)
  std::uint64_t queued = 0;       ///< still waiting for their time
  double delay_sum_ms = 0;        ///< measured time from arrival to sending, summed over `out`

  /// Mean measured added delay of the datagrams sent, ms.
  double meanDelayMs() const { return out ? delay_sum_ms / double(out) : 0.0; }
};

/// Everything the proxy counted.
struct ProxyStats {
  FlowStats to_server;
  FlowStats to_client;
  std::uint64_t clients = 0;          ///< client addresses seen
  std::uint64_t refused_clients = 0;  ///< datagrams from new clients over ProxyConfig::max_clients

  /// Mean measured added delay over both directions, ms.
  double meanDelayMs() const;
};

/// Where the proxy listens and what it forwards to.
struct ProxyConfig {
  std::string listen_address = "127.0.0.1";
  std::uint16_t listen_port = 0;  ///< 0: the system picks one (see Conditioner::port)
  std::string forward_host = "127.0.0.1";
  std::uint16_t forward_port = 0;
  Faults faults;
  std::size_t max_clients = 64;
  double client_idle_s = 120;  ///< a client silent (both ways) this long is forgotten
};

/// The proxy. Single-threaded: poll() does all the work.
class Conditioner {
 public:
  /// Binds the listening socket and resolves the target; throws std::runtime_error with the
  /// reason, std::invalid_argument for invalid faults.
  explicit Conditioner(const ProxyConfig& config);
  /// Closes every socket; datagrams still queued are not sent.
  ~Conditioner();
  Conditioner(const Conditioner&) = delete;
  Conditioner& operator=(const Conditioner&) = delete;

  /// The port the proxy listens on.
  std::uint16_t port() const { return port_; }
  /// Waits up to `timeout_ms` (less if a delayed datagram is due) for datagrams, forwards
  /// them and sends whatever is due. When `wake_fd` is given, also returns as soon as it is
  /// readable, and then returns true.
  bool poll(int timeout_ms, int wake_fd = -1);
  /// The counts so far.
  ProxyStats stats() const;
  /// Starts (true) or ends (false) a blackout: while it lasts every datagram, both ways, is
  /// dropped, those already queued included (a dead path, not a slow one).
  void setBlackout(bool on) { blackout_ = on; }
  /// True during a blackout.
  bool blackout() const { return blackout_; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Client {
    int socket = -1;  // connected to the target
    sockaddr_in address{};
    Clock::time_point last_active;
    std::size_t pending = 0;  // datagrams queued to or from this client
  };
  struct Pending {
    Clock::time_point due;
    std::uint64_t order;  // FIFO among equal due times
    Direction direction;
    std::uint64_t client;
    Clock::time_point arrived;
    std::vector<std::uint8_t> bytes;
    bool operator>(const Pending& o) const { return due != o.due ? due > o.due : order > o.order; }
  };

  void receiveFromClients(Clock::time_point now);
  void receiveFromServer(std::uint64_t key, Client& c, Clock::time_point now);
  void schedule(Direction d, std::uint64_t client, std::vector<std::uint8_t> bytes, Clock::time_point now);
  void sendDue(Clock::time_point now);
  void forgetIdle(Clock::time_point now);
  FlowStats& flow(Direction d) { return d == Direction::ToServer ? stats_.to_server : stats_.to_client; }

  ProxyConfig config_;
  FaultModel faults_;
  int listen_socket_ = -1;
  std::uint16_t port_ = 0;
  sockaddr_in target_{};
  std::map<std::uint64_t, Client> clients_;  // by (IPv4 << 16 | port)
  std::vector<Pending> queue_;               // a min-heap on (due, order)
  std::uint64_t next_order_ = 0;
  Clock::time_point last_sweep_;
  ProxyStats stats_;
  std::vector<std::uint8_t> buffer_;
  bool blackout_ = false;
};

}  // namespace kumite::netcond
