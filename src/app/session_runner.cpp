#include "session_runner.h"

#include <map>

namespace kumite::app {
namespace {

// The window's own options (client_options.cpp); true for those that take a value.
const std::map<std::string, bool>& windowOptions() {
  static const std::map<std::string, bool> options = {
      {"--size", true},  {"--palette", true}, {"--script", true},      {"--screenshot", true}, {"--swap-buttons", false},
      {"--mute", false}, {"--no-hud", false}, {"--fullscreen", false}, {"--volume", true},     {"--script-start", true}};
  return options;
}

}  // namespace

void splitWindowArgs(const std::vector<std::string>& args, std::vector<std::string>& own, std::vector<std::string>& window) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const auto it = windowOptions().find(args[i].substr(0, args[i].find('=')));
    if (it == windowOptions().end()) {
      own.push_back(args[i]);
      continue;
    }
    window.push_back(args[i]);
    if (it->second && args[i].find('=') == std::string::npos && i + 1 < args.size()) window.push_back(args[++i]);
  }
}

sigset_t blockStopSignals() {
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  sigaddset(&stop, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  return stop;
}

bool takeStopSignal(const sigset_t& stop) {
  sigset_t pending;
  sigpending(&pending);
  if (!sigismember(&pending, SIGINT) && !sigismember(&pending, SIGTERM) && !sigismember(&pending, SIGHUP)) return false;
  int sig = 0;
  sigwait(&stop, &sig);
  return true;
}

void printEvents(Session& session, const char* who, bool quiet) {
  for (const SessionEvent& e : session.pollEvents()) {
    if (quiet || e.kind == SessionEvent::Kind::Hit) continue;
    std::fprintf(stderr, "kumite %s: %s\n", who, e.text.c_str());
  }
}

}  // namespace kumite::app
