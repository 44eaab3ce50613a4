#pragma once
// A child program the harness runs (a peer, the conditioner): started with its output on
// pipes, read line by line without blocking, each line also copied to a log file; signalled
// (SIGSTOP, SIGCONT, SIGKILL, SIGUSR1...) and reaped by the harness. The destructor kills a
// child still running, so no process outlives the harness.

#include <chrono>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace kumite::desync {

/// One line a child wrote, with the time the harness read it.
struct ChildLine {
  bool err = false;  ///< stderr (else stdout)
  std::string text;
  std::chrono::steady_clock::time_point at;
};

/// A running (or finished) child program.
class ChildProcess {
 public:
  /// Starts `argv` (argv[0] a path); stdout and stderr are piped, and copied to `log_path`.
  /// Throws std::runtime_error when it cannot be started.
  ChildProcess(std::string name, const std::vector<std::string>& argv, const std::string& log_path);
  /// Kills the child if it is still running and reaps it.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Reads what the child wrote since the last call (complete lines only, until it exits).
  std::vector<ChildLine> readLines();
  /// Sends `sig`; false if the child is gone.
  bool signal(int sig);
  /// Reaps the child if it has exited; true once it has.
  bool poll();
  /// Its exit code (128 + signal number when killed); set once poll() returned true.
  std::optional<int> exitCode() const { return exit_code_; }
  /// Its name, for reports.
  const std::string& name() const { return name_; }
  /// Its process id.
  pid_t pid() const { return pid_; }
  /// The command line, for reports.
  std::string commandLine() const;

 private:
  void drain(int fd, bool err, std::string& partial, std::vector<ChildLine>& out, bool flush);
  std::string name_;
  std::vector<std::string> argv_;
  pid_t pid_ = -1;
  int out_fd_ = -1, err_fd_ = -1, log_fd_ = -1;
  std::string out_partial_, err_partial_;
  std::optional<int> exit_code_;
};

}  // namespace kumite::desync
