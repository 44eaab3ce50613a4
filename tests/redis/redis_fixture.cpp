#include "redis_fixture.h"

#include <arpa/inet.h>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <netinet/in.h>
#include <random>
#include <sstream>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace kumite::test {
namespace {

using Clock = std::chrono::steady_clock;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Waits for `pid` to exit for at most `timeout`; true if it did (and was reaped).
bool waitExit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || r < 0) return true;
    if (Clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace

std::uint16_t freeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("redis fixture: socket() failed");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(fd);
    throw std::runtime_error("redis fixture: cannot bind a loopback port");
  }
  ::close(fd);
  return ntohs(a.sin_port);
}

RedisServer::RedisServer(std::optional<std::uint16_t> replica_of, std::chrono::milliseconds timeout) : replica_of_(replica_of) {
  std::random_device rd;
  dir_ = std::filesystem::temp_directory_path() / ("kumite-redis-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(dir_);
  // A port found free can be taken before redis binds it: try a few.
  for (int attempt = 0;; ++attempt) {
    port_ = freeLoopbackPort();
    try {
      launch(timeout);
      return;
    } catch (const std::exception&) {
      if (attempt == 2) {
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
        throw;
      }
    }
  }
}

RedisServer::~RedisServer() {
  stop();
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::string RedisServer::url(const std::string& match) const {
  return "redis://127.0.0.1:" + std::to_string(port_) + "/" + match;
}

void RedisServer::launch(std::chrono::milliseconds timeout) {
  const std::string port = std::to_string(port_);
  const std::string log = (dir_ / "redis.log").string();
  std::vector<std::string> args{
      "redis-server", "--port",    port, "--bind",      "127.0.0.1", "--save",           "",   "--appendonly", "no", "--dir",
      dir_.string(),  "--logfile", log,  "--daemonize", "no",        "--protected-mode", "yes"};
  if (replica_of_) {
    args.insert(args.end(), {"--replicaof", "127.0.0.1", std::to_string(*replica_of_)});
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("redis fixture: fork failed");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test
    if (::getppid() != parent) ::_exit(1);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execvp("redis-server", argv.data());
    ::_exit(127);
  }
  pid_ = pid;
  try {
    waitReady(timeout);
  } catch (...) {
    kill();
    throw;
  }
}

void RedisServer::waitReady(std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  const std::string want = replica_of_ ? "master_link_status:up" : "PONG";
  const std::string probe = replica_of_ ? "info replication" : "ping";
  for (;;) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error("redis-server on port " + std::to_string(port_) + " exited at start:\n" +
                               slurp(dir_ / "redis.log"));
    }
    if (cli(probe, std::chrono::milliseconds(1000)).find(want) != std::string::npos) return;
    if (Clock::now() >= until)
      throw std::runtime_error("redis-server on port " + std::to_string(port_) + " was not ready in time:\n" +
                               slurp(dir_ / "redis.log"));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void RedisServer::kill() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  waitExit(pid_, std::chrono::seconds(5));
  pid_ = -1;
}

void RedisServer::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  if (!waitExit(pid_, std::chrono::seconds(3))) {
    ::kill(pid_, SIGKILL);
    waitExit(pid_, std::chrono::seconds(5));
  }
  pid_ = -1;
}

void RedisServer::restart(std::chrono::milliseconds timeout) {
  stop();
  launch(timeout);
}

std::string RedisServer::cli(const std::string& args, std::chrono::milliseconds timeout) const {
  // `timeout` bounds redis-cli even against a server that accepts and never answers.
  const double seconds = std::chrono::duration<double>(timeout).count();
  const std::string cmd =
      "timeout -s KILL " + std::to_string(seconds) + " redis-cli -h 127.0.0.1 -p " + std::to_string(port_) + " " + args + " 2>&1";
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

}  // namespace kumite::test
