// `kumite spectate`: parses the command line into a SpectatorSessionConfig, then follows the
// match headless (the log on stderr, the summary and the final line on stdout) or shows it
// in the window.

#include "spectate_main.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli.h"
#include "kumite/game/spectator_session.h"
#include "kumite/sim/hash.h"
#include "net/endpoint.h"
#include "net/wire.h"
#include "session_runner.h"
#include "stream_outputs.h"
#if KUMITE_HAS_CLIENT
#include "spectator_window.h"
#endif

namespace po = boost::program_options;

namespace kumite::app {
namespace {

struct SpectateOptions {
  SpectatorSessionConfig config;
  bool headless = false, quiet = false;
  std::uint32_t stop_frame = 0;  // leave after this frame (0: at the end of the match)
  std::string json;
  std::vector<std::string> window_args;
};

po::options_description spectateOptions() {
  po::options_description o("kumite spectate HOST[:PORT]: watch a match");
  o.add_options()("help,h", "show this help")("headless", "no window: follow the match and print its final line")(
      "name", po::value<std::string>()->value_name("NAME"), "your name in the host's log (default: $USER)")(
      "timeout-ms", po::value<int>()->default_value(5000)->value_name("MS"), "a silent host is lost after MS milliseconds")(
      "frames", po::value<long long>()->value_name("N"), "leave after frame N (default: at the end of the match)")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the end-of-run numbers as JSON to FILE")(
      "quiet", "headless: no log lines on stderr");
  addPublishOption(o, "the match as you watch it (re-publishing it for more spectators)");
  addRecordOption(o, "the match as you watch it");
  addDataOption(o);
  return o;
}

SpectateOptions parseSpectate(const std::vector<std::string>& args, const po::options_description& opts, po::variables_map& vm) {
  std::vector<std::string> own, window;
  splitWindowArgs(std::vector<std::string>(args.begin() + 1, args.end()), own, window);
  po::positional_options_description pos;
  pos.add("address", 1);
  po::options_description all = opts;
  all.add_options()("address", po::value<std::string>(), "HOST[:PORT]");
  try {
    po::store(po::command_line_parser(own).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  SpectateOptions p;
  p.headless = vm.count("headless") > 0;
  p.quiet = vm.count("quiet") > 0;
  p.window_args = window;
  if (p.headless && !window.empty()) throw UsageError(window.front() + " is a window option; --headless has no window");
  if (vm.count("help")) return p;
  if (!vm.count("address")) throw UsageError("kumite spectate needs the host's address: kumite spectate HOST[:PORT]");
  const std::string address = vm["address"].as<std::string>();
  try {
    const net::Endpoint e = net::parseEndpoint(address);
    p.config.host_address = e.host;
    p.config.host_port = e.port;
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const char* user = std::getenv("USER");
  p.config.name = vm.count("name") ? vm["name"].as<std::string>() : (user && *user ? user : "spectator");
  if (p.config.name.size() > net::kMaxNameBytes && !vm.count("name")) p.config.name.resize(net::kMaxNameBytes);
  if (!vm.count("name") && !net::textProblem(p.config.name, net::kMaxNameBytes).empty()) p.config.name = "spectator";
  if (const std::string problem = net::textProblem(p.config.name, net::kMaxNameBytes); !problem.empty() || p.config.name.empty())
    throw UsageError("--name: " + (p.config.name.empty() ? std::string("must not be empty") : problem));
  p.config.timeout_ms = vm["timeout-ms"].as<int>();
  if (p.config.timeout_ms < 200 || p.config.timeout_ms > 600000) throw UsageError("--timeout-ms must be 200 to 600000");
  if (vm.count("frames")) {
    const long long n = vm["frames"].as<long long>();
    if (n < 1 || n > 100'000'000) throw UsageError("--frames must be between 1 and 100000000");
    p.stop_frame = static_cast<std::uint32_t>(n);
  }
  if (vm.count("json")) p.json = vm["json"].as<std::string>();
  return p;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string summaryText(const SpectatorSummary& s) {
  std::ostringstream o;
  o << "end: " << s.end << (s.complete ? " (watched to the end" : " (not watched to the end")
    << (s.agreed ? ", the players agreed on the final state)" : ")") << ": " << s.reason << "\n";
  o << "watched: " << s.names[0] << " (host) against " << s.names[1] << " from frame " << s.first_frame << ", "
    << fixed(s.behind_s_mean, 2) << " s behind live on average (at most " << fixed(s.behind_s_max, 2) << " s)\n";
  o << "net: " << fixed(s.bytes_in_per_s / 1000, 2) << " kB/s in (the host's upload to this spectator, ENet's headers included), "
    << fixed(s.bytes_out_per_s / 1000, 2) << " kB/s out over " << fixed(s.seconds, 1) << " s\n";
  o << "hash checks: " << s.hashes_checked << " against the host's, " << s.desyncs << " differed; snapshots " << s.snapshots
    << " received\n";
  return o.str();
}

nlohmann::ordered_json summaryJson(const SpectatorSummary& s, const MatchState& end, const Model& model) {
  return {{"role", "spectate"},
          {"frame", end.frame},
          {"hash", hashHex(end.hash(model))},
          {"score", {end.fighters[0].score, end.fighters[1].score}},
          {"end", s.end},
          {"complete", s.complete},
          {"agreed", s.agreed},
          {"reason", s.reason},
          {"names", {s.names[0], s.names[1]}},
          {"first_frame", s.first_frame},
          {"seconds", s.seconds},
          {"bytes_in", s.bytes_in},
          {"bytes_out", s.bytes_out},
          {"bytes_in_per_s", s.bytes_in_per_s},
          {"bytes_out_per_s", s.bytes_out_per_s},
          {"hashes_checked", s.hashes_checked},
          {"desyncs", s.desyncs},
          {"snapshots", s.snapshots},
          {"behind_s_mean", s.behind_s_mean},
          {"behind_s_max", s.behind_s_max}};
}

int exitCode(const SpectatorSummary& s, bool stopped) {
  if (!s.started) return s.end == "quit" ? 130 : 5;
  if (s.end == "quit" && s.reason == "interrupted") return 130;
  return s.complete || stopped ? 0 : 6;
}

int runHeadlessSpectator(const Model& model, const SpectateOptions& p, StreamOutputs* outputs) {
  const sigset_t stop = blockStopSignals();
  SpectatorSession session(model, p.config);
  auto last = std::chrono::steady_clock::now();
  bool stopped = false;
  while (!session.finished()) {
    if (takeStopSignal(stop)) session.quit("interrupted");
    const auto now = std::chrono::steady_clock::now();
    session.update(std::chrono::duration<double>(now - last).count());
    last = now;
    printEvents(session, "spectate", p.quiet);
    if (p.stop_frame > 0 && session.current().frame >= p.stop_frame && !session.finished()) {
      stopped = true;
      session.quit("left after frame " + std::to_string(session.current().frame));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  printEvents(session, "spectate", p.quiet);
  if (outputs) outputs->finish();
  const SpectatorSummary s = session.summary();
  const MatchState& end = session.current();
  if (!s.started) {
    if (p.quiet) std::fprintf(stderr, "kumite spectate: %s\n", s.reason.c_str());
    return exitCode(s, stopped);
  }
  std::cout << summaryText(s);
  if (!p.json.empty()) writeJson(p.json, summaryJson(s, end, model));
  std::printf("frame=%u hash=%s score=%d:%d\n", end.frame, hashHex(end.hash(model)).c_str(), end.fighters[0].score,
              end.fighters[1].score);
  std::fflush(stdout);
  return exitCode(s, stopped);
}

}  // namespace

ModeEnd runSpectate(const std::vector<std::string>& args) {
  const po::options_description opts = spectateOptions();
  po::variables_map vm;
  SpectateOptions p = parseSpectate(args, opts, vm);
  if (vm.count("help")) {
    std::cout << "usage: kumite spectate HOST[:PORT] [options]\n\n"
              << opts
              << "\nIn a window the window's own options also apply (--size, --palette, --mute, --no-hud,\n"
                 "--script FILE, --screenshot PATH: written when the window closes after --frames).\n"
                 "Headless spectators end with the players' line: frame=<N> hash=<16 hex digits> score=<a>:<b>\n"
                 "The host decides how far behind live spectators watch (kumite host --spectator-delay).\n"
                 "exit codes: 0 watched to the end (or to --frames), 2 bad command line, 3 bad data, 4 no display,\n"
                 "            5 refused or unreachable, 6 the host went away before the end, 130 interrupted\n";
    return ModeEnd(0);
  }
  const Model model = loadModelFrom(vm);
  blockStopSignals();  // before the publisher's thread starts, so it inherits the mask
  // Declared before the session, which feeds it, so it outlives it.
  const std::unique_ptr<StreamOutputs> outputs = streamOutputsFrom(vm, model, "kumite spectate", p.quiet, !p.headless);
  p.config.copy = outputs.get();
  if (p.headless) return ModeEnd(runHeadlessSpectator(model, p, outputs.get()));
#if KUMITE_HAS_CLIENT
  const auto w = watchInWindow<SpectatorSession>(p.window_args, model, p.config, p.stop_frame, outputs.get(), "the host");
  if (!w.session) return w.end;
  const SpectatorSummary s = w.session->summary();
  if (s.started) std::cout << summaryText(s);
  if (!p.json.empty() && s.started) writeJson(p.json, summaryJson(s, w.session->current(), model));
  ModeEnd end = w.end;
  if (end.code == 0 && !s.started) end.code = exitCode(s, w.stopped);
  return end;
#else
  throw UsageError("this build has no window: use --headless");
#endif
}

}  // namespace kumite::app
