#pragma once
// Real redis-server processes for tests: started on a free 127.0.0.1 port with no
// persistence (--save '' --appendonly no), in a private folder, as a primary or as a replica
// of one (--replicaof), and always stopped: by stop(), by the destructor on every path, and
// by the kernel if the test process dies (PR_SET_PDEATHSIG). Every wait is bounded.
// Link kumite_redis_fixture to use it; tests/redis_fixture.sh is the same for bash tests.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <sys/types.h>

namespace kumite::test {

/// One redis-server process on 127.0.0.1.
class RedisServer {
 public:
  /// Starts a primary on a free port; with `replica_of`, a replica of the primary on that
  /// port, waiting until its link to the primary is up. Throws std::runtime_error (with the
  /// server's log) if it is not serving within `timeout`.
  explicit RedisServer(std::optional<std::uint16_t> replica_of = std::nullopt,
                       std::chrono::milliseconds timeout = std::chrono::seconds(10));
  /// Stops the server (SIGTERM, then SIGKILL after 3 s).
  ~RedisServer();
  RedisServer(const RedisServer&) = delete;
  RedisServer& operator=(const RedisServer&) = delete;

  /// The port it listens on (kept across kill() and restart()).
  std::uint16_t port() const { return port_; }
  /// "redis://127.0.0.1:PORT/" + match.
  std::string url(const std::string& match) const;
  /// True while the process runs.
  bool running() const { return pid_ > 0; }
  /// Kills the server at once (SIGKILL), as a crash would; its data is gone.
  void kill();
  /// Stops the server politely and waits for it.
  void stop();
  /// Starts it again on the same port (empty: no persistence).
  void restart(std::chrono::milliseconds timeout = std::chrono::seconds(10));
  /// Runs `redis-cli -p PORT ARGS...` and returns its output (bounded by `timeout`).
  std::string cli(const std::string& args, std::chrono::milliseconds timeout = std::chrono::seconds(5)) const;

 private:
  void launch(std::chrono::milliseconds timeout);
  void waitReady(std::chrono::milliseconds timeout);

  std::optional<std::uint16_t> replica_of_;
  std::filesystem::path dir_;
  std::uint16_t port_ = 0;
  pid_t pid_ = -1;
};

/// A TCP port on 127.0.0.1 that was free a moment ago.
std::uint16_t freeLoopbackPort();

}  // namespace kumite::test
