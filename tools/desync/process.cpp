#include "process.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdexcept>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables): the C library's, for posix_spawn

namespace kumite::desync {

ChildProcess::ChildProcess(std::string name, const std::vector<std::string>& argv, const std::string& log_path)
    : name_(std::move(name)), argv_(argv) {
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("cannot create a pipe for " + name_);
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    throw std::runtime_error("cannot create a pipe for " + name_);
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, err[1], STDERR_FILENO);
  // The child starts with no signals blocked, whatever the harness blocks.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  std::vector<char*> args;
  for (const std::string& a : argv_) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = posix_spawn(&pid_, args[0], &fa, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  ::close(out[1]);
  ::close(err[1]);
  out_fd_ = out[0];
  err_fd_ = err[0];
  if (rc != 0) {
    ::close(out_fd_);
    ::close(err_fd_);
    out_fd_ = err_fd_ = -1;
    pid_ = -1;
    throw std::runtime_error("cannot start " + argv_[0] + ": " + std::strerror(rc));
  }
  ::fcntl(out_fd_, F_SETFL, O_NONBLOCK);
  ::fcntl(err_fd_, F_SETFL, O_NONBLOCK);
  log_fd_ = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const std::string head = "$ " + commandLine() + "\n";
  if (log_fd_ >= 0 && ::write(log_fd_, head.data(), head.size()) < 0) {
    ::close(log_fd_);
    log_fd_ = -1;
  }
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !exit_code_) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  for (int fd : {out_fd_, err_fd_, log_fd_})
    if (fd >= 0) ::close(fd);
}

std::string ChildProcess::commandLine() const {
  std::string s;
  for (const std::string& a : argv_) s += (s.empty() ? "" : " ") + a;
  return s;
}

void ChildProcess::drain(int fd, bool err, std::string& partial, std::vector<ChildLine>& out, bool flush) {
  if (fd < 0) return;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    if (log_fd_ >= 0 && ::write(log_fd_, buf, static_cast<std::size_t>(n)) < 0) {
      ::close(log_fd_);
      log_fd_ = -1;
    }
    partial.append(buf, static_cast<std::size_t>(n));
  }
  const auto now = std::chrono::steady_clock::now();
  for (std::size_t nl; (nl = partial.find('\n')) != std::string::npos;) {
    out.push_back({err, partial.substr(0, nl), now});
    partial.erase(0, nl + 1);
  }
  if (flush && !partial.empty()) {
    out.push_back({err, partial, now});
    partial.clear();
  }
}

std::vector<ChildLine> ChildProcess::readLines() {
  std::vector<ChildLine> out;
  drain(out_fd_, false, out_partial_, out, exit_code_.has_value());
  drain(err_fd_, true, err_partial_, out, exit_code_.has_value());
  return out;
}

bool ChildProcess::signal(int sig) { return pid_ > 0 && !exit_code_ && ::kill(pid_, sig) == 0; }

bool ChildProcess::poll() {
  if (exit_code_) return true;
  if (pid_ <= 0) return true;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r != pid_) return false;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return true;
}

}  // namespace kumite::desync
