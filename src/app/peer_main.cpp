// `kumite host` / `kumite join`: parses the command line into a PeerSessionConfig, then either
// pumps the session headless (bots and tests: every log line on stderr, the summary and the
// final line on stdout) or hands it to the window.

#include "peer_main.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli.h"
#include "game/replay_folder.h"
#include "kumite/game/peer_session.h"
#include "kumite/sim/hash.h"
#include "net/endpoint.h"
#include "net/match_code.h"
#include "net/stun.h"
#include "net/transport.h"
#include "net/wire.h"
#include "session_runner.h"
#include "stream_outputs.h"
#if KUMITE_HAS_CLIENT
#include "client/client_main.h"
#endif

namespace po = boost::program_options;

namespace kumite::app {
namespace {

struct PeerOptions {
  PeerSessionConfig config;
  std::string join_code;  // joiner: the host's match code when joined by one
  bool headless = false;
  bool quiet = false;
  int status_interval_ms = 0;  // headless status lines (0: none)
  std::string json;
  std::vector<std::string> window_args;  // options the window parses
};

po::options_description commonOptions(bool host) {
  po::options_description o(host ? "kumite host: wait for a player to join, then play"
                                 : "kumite join HOST[:PORT]: play against a host");
  o.add_options()("help,h", "show this help")("headless", "no window: an AI plays this side (needs --ai)")(
      "ai", po::value<int>()->value_name("LEVEL"), "an AI commander gives this fighter's tasks, level 1 (easiest) to 3")(
      "generations", po::value<int>()->value_name("N"),
      "planner generations per frame (default: the AI level's, or the paper's 4)")(
      "threads", po::value<int>()->default_value(0)->value_name("N"), "planner threads (0: all cores)")(
      "name", po::value<std::string>()->value_name("NAME"), "your name as the opponent sees it (default: $USER)")(
      "delay", po::value<int>()->default_value(0)->value_name("D"),
      "input delay in frames, 1-30 (0: follow the round trip, the planning time and the game speed)")(
      "timeout-ms", po::value<int>()->default_value(5000)->value_name("MS"), "a silent opponent is lost after MS milliseconds")(
      "frames", po::value<long long>()->value_name("N"), "stop after frame N (both peers stop together; a window then closes)")(
      "record", po::value<std::string>()->value_name("FILE"),
      "save the match record to FILE when the match ends, however it ends")("json", po::value<std::string>()->value_name("FILE"),
                                                                            "also write the end-of-run numbers as JSON to FILE")(
      "quiet", "headless: no log lines on stderr")(
      "stun", po::value<std::string>()->value_name("HOST[:PORT]"),
      (std::string(host ? "STUN server that tells this host its public address (default: "
                        : "with --code-out: STUN server that tells this side its public address (default: ") +
       net::kDefaultStunServer + "; none: skip)")
          .c_str())("punch-timeout", po::value<int>()->default_value(120)->value_name("S"),
                    "hole punching gives up after S seconds")(
      "debug-perturb", po::value<std::vector<std::string>>()->composing()->value_name("FIELD:EPS:FRAME"),
      "debug: add EPS to state field FIELD on this peer right after frame FRAME (forces a desync; repeatable; "
      "kumite-desync fields lists the fields); a bare frame F adds 1e-6 rad/s to fighter 0's first joint velocity")(
      "dump-dir", po::value<std::string>()->value_name("DIR"),
      "on every desync write the states of the desynced frame to DIR as text (the joiner also the host's snapshot)")(
      "status-interval", po::value<int>()->value_name("MS"),
      "headless: a status line on stderr every MS ms (frame, round trip, input delay, waiting, stalls, desyncs)");
  if (host)
    o.add_options()("port", po::value<int>()->default_value(net::kDefaultPort)->value_name("P"),
                    "UDP port to listen on (0: any free one)")(
        "bind", po::value<std::string>()->default_value("0.0.0.0")->value_name("ADDR"), "local address to listen on")(
        "seed", po::value<unsigned long long>()->default_value(1)->value_name("S"), "seed of the match (planners and AIs)")(
        "distance", po::value<double>()->value_name("M"), "start distance between the fighters in metres (default: params.kv)")(
        "speed", po::value<double>()->value_name("X"),
        "game speed, 0.12 to 1.0 of real time (default: 0.2 in a window, 1.0 headless)")(
        "hash-interval", po::value<int>()->default_value(30)->value_name("H"),
        "frames between hash checks (30 = 1 s of game time)")(
        "spectator-delay", po::value<double>()->default_value(2.0, "2")->value_name("S"),
        "spectators see each frame S seconds after it was played (anti-ghosting; 0 for friends)")(
        "max-spectators", po::value<int>()->default_value(32)->value_name("N"),
        "spectators served at once (0: none); more are refused")("no-port-mapping",
                                                                 "do not ask the router to forward the port (UPnP IGD, NAT-PMP)")(
        "peer", po::value<std::string>()->value_name("CODE"),
        "the joiner's match code (from kumite join HOSTCODE --code-out): punch a hole to it through both routers")(
        "debug-no-snapshots", "debug: never send a snapshot, so a desync stays uncorrected (kumite-desync match --no-snapshots)");
  if (host)
    addPublishOption(o, "the match as spectators see it (--spectator-delay behind)");
  else
    o.add_options()("code-out", "joining by the host's match code: print this side's code for the host and punch a hole to it");
  addDataOption(o);
  return o;
}

std::string defaultName(bool host) {
  const char* user = std::getenv("USER");
  std::string name = user && *user ? user : (host ? "host" : "joiner");
  if (name.size() > net::kMaxNameBytes) name.resize(net::kMaxNameBytes);
  return net::textProblem(name, net::kMaxNameBytes).empty() ? name : (host ? "host" : "joiner");
}

// --debug-perturb values: FIELD:EPS:FRAME each, or the old bare frame number.
void perturbOptions(const std::vector<std::string>& values, PeerSessionConfig& c, const Model& model) {
  for (const std::string& v : values) {
    if (!v.empty() && v.find(':') == std::string::npos) {
      long long f = 0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), f);
      if (ec != std::errc() || end != v.data() + v.size() || f < 1 || f > 100'000'000)
        throw UsageError("--debug-perturb takes FIELD:EPS:FRAME or a frame from 1 on, got '" + v + "'");
      c.perturb_frame = f;
      continue;
    }
    try {
      FieldPerturbation fp = parseFieldPerturbation(v, model, true);
      if (fp.frame < 1) throw std::invalid_argument("the frame must be 1 or later");
      c.perturbations.push_back(std::move(fp));
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--debug-perturb: ") + e.what());
    }
  }
}

PeerOptions parsePeer(const std::vector<std::string>& args, const po::options_description& opts, bool host,
                      po::variables_map& vm) {
  std::vector<std::string> own, window;
  splitWindowArgs(std::vector<std::string>(args.begin() + 1, args.end()), own, window);
  po::positional_options_description pos;
  po::options_description all = opts;
  if (!host) {
    pos.add("address", 1);
    all.add_options()("address", po::value<std::string>(), "HOST[:PORT] or CODE");
  }
  vm = parseArgs(own, all, &pos);
  PeerOptions p;
  PeerSessionConfig& c = p.config;
  c.host = host;
  p.headless = vm.count("headless") > 0;
  p.quiet = vm.count("quiet") > 0;
  p.window_args = window;
  if (p.headless && !window.empty()) throw UsageError(window.front() + " is a window option; --headless has no window");
  if (vm.count("help")) return p;

  // The suite's tests set KUMITE_NO_DISCOVERY=1: no router or STUN traffic unless asked for.
  const char* no_discovery = std::getenv("KUMITE_NO_DISCOVERY");
  const bool discovery = !(no_discovery && std::string(no_discovery) == "1");
  const bool code_out = !host && vm.count("code-out");
  std::string stun = discovery && (host || code_out) ? net::kDefaultStunServer : "";
  if (vm.count("stun")) stun = vm["stun"].as<std::string>() == "none" ? "" : vm["stun"].as<std::string>();
  if (!stun.empty()) {
    try {
      net::parseEndpoint(stun, net::kStunPort);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--stun: ") + e.what());
    }
  }
  c.stun_server = stun;
  const int punch = vm["punch-timeout"].as<int>();
  if (punch < 1 || punch > 3600) throw UsageError("--punch-timeout must be 1 to 3600 seconds");
  c.punch_timeout_ms = punch * 1000;
  if (!host) {
    if (!vm.count("address"))
      throw UsageError("kumite join needs the host's address or match code: kumite join HOST[:PORT] | CODE");
    const std::string address = vm["address"].as<std::string>();
    try {
      if (net::looksLikeMatchCode(address)) {
        const net::MatchCode code = net::parseMatchCode(address);
        if (code.side != net::CodeSide::Host)
          throw UsageError("'" + address + "' is a joiner's code: the host uses it, with kumite host --peer " + address);
        c.join_address = net::ipv4Text(code.ipv4);
        c.join_port = code.port;
        p.join_code = net::formatMatchCode(code);
        if (code_out) c.peer_code = p.join_code;
      } else {
        const net::Endpoint e = net::parseEndpoint(address);
        c.join_address = e.host;
        c.join_port = e.port;
      }
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    if (code_out && p.join_code.empty())
      throw UsageError("--code-out goes with the host's match code: kumite join CODE --code-out");
    if (code_out && stun.empty())
      throw UsageError("--code-out needs a STUN server to learn this side's public address (--stun HOST[:PORT], not none)");
  } else {
    c.port_mapping = discovery && !vm.count("no-port-mapping");
    if (vm.count("peer")) {
      try {
        const net::MatchCode code = net::parseMatchCode(vm["peer"].as<std::string>());
        if (code.side != net::CodeSide::Joiner)
          throw UsageError("--peer " + vm["peer"].as<std::string>() +
                           " is a host's code: the joiner uses it, with kumite join CODE --code-out");
        c.peer_code = net::formatMatchCode(code);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--peer: ") + e.what());
      }
    }
    const int port = vm["port"].as<int>();
    if (port < 0 || port > 65535) throw UsageError("--port must be 0 to 65535");
    c.port = static_cast<std::uint16_t>(port);
    c.bind_address = vm["bind"].as<std::string>();
    c.seed = vm["seed"].as<unsigned long long>();
    if (vm.count("distance")) {
      c.start_distance = vm["distance"].as<double>();
      if (!(c.start_distance >= 0.4 && c.start_distance <= 3.0))
        throw UsageError("--distance must be between 0.4 and 3.0 metres");
    }
    c.game_speed = vm.count("speed") ? vm["speed"].as<double>() : (p.headless ? 1.0 : 0.2);
    if (!(c.game_speed >= 0.12 - 1e-9 && c.game_speed <= 1.0 + 1e-9)) throw UsageError("--speed must be between 0.12 and 1.0");
    c.hash_interval = vm["hash-interval"].as<int>();
    if (c.hash_interval < 1 || c.hash_interval > 3000) throw UsageError("--hash-interval must be 1 to 3000 frames");
    c.spectator_delay = vm["spectator-delay"].as<double>();
    if (!(c.spectator_delay >= 0 && c.spectator_delay <= 600)) throw UsageError("--spectator-delay must be 0 to 600 seconds");
    c.max_spectators = vm["max-spectators"].as<int>();
    if (c.max_spectators < 0 || c.max_spectators > 1000) throw UsageError("--max-spectators must be 0 to 1000");
  }
  c.name = vm.count("name") ? vm["name"].as<std::string>() : defaultName(host);
  if (const std::string problem = net::textProblem(c.name, net::kMaxNameBytes); !problem.empty() || c.name.empty())
    throw UsageError("--name: " + (c.name.empty() ? std::string("must not be empty") : problem));
  if (vm.count("ai")) {
    c.ai_level = vm["ai"].as<int>();
    if (c.ai_level < 1 || c.ai_level > 3) throw UsageError("--ai must be 1, 2 or 3");
  }
  if (p.headless && c.ai_level == 0) throw UsageError("--headless needs --ai LEVEL: someone has to give the fighter its tasks");
  if (vm.count("generations")) {
    c.generations = vm["generations"].as<int>();
    if (c.generations < 1 || c.generations > 64) throw UsageError("--generations must be 1 to 64");
  }
  c.threads = vm["threads"].as<int>();
  if (c.threads < 0 || c.threads > 256) throw UsageError("--threads must be between 0 and 256");
  c.input_delay = vm["delay"].as<int>();
  if (c.input_delay < 0 || c.input_delay > net::kMaxInputDelay) throw UsageError("--delay must be 0 (automatic) to 30 frames");
  c.timeout_ms = vm["timeout-ms"].as<int>();
  if (c.timeout_ms < 200 || c.timeout_ms > 600000) throw UsageError("--timeout-ms must be 200 to 600000");
  if (vm.count("frames")) {
    const long long n = vm["frames"].as<long long>();
    if (n < 1 || n > 100'000'000) throw UsageError("--frames must be between 1 and 100000000");
    c.stop_frame = static_cast<std::uint32_t>(n);
  }
  if (vm.count("debug-perturb")) perturbOptions(vm["debug-perturb"].as<std::vector<std::string>>(), c, loadModelFrom(vm));
  if (vm.count("dump-dir")) {
    c.dump_dir = vm["dump-dir"].as<std::string>();
    std::error_code ec;
    std::filesystem::create_directories(c.dump_dir, ec);
    if (!std::filesystem::is_directory(c.dump_dir)) throw UsageError("--dump-dir: cannot create the folder " + c.dump_dir);
  }
  if (host && vm.count("debug-no-snapshots")) c.send_snapshots = false;
  if (vm.count("status-interval")) {
    if (!p.headless) throw UsageError("--status-interval is for --headless peers");
    p.status_interval_ms = vm["status-interval"].as<int>();
    if (p.status_interval_ms < 10 || p.status_interval_ms > 600000) throw UsageError("--status-interval must be 10 to 600000 ms");
  }
  if (vm.count("record")) c.record_path = vm["record"].as<std::string>();
  if (!p.quiet)
    c.late_log = [host](const std::string& line) {
      std::fprintf(stderr, "kumite %s: %s\n", host ? "host" : "join", line.c_str());
    };
  if (vm.count("json")) p.json = vm["json"].as<std::string>();
  return p;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string summaryText(const PeerSummary& s) {
  std::ostringstream o;
  o << "end: " << s.end << (s.agreed ? " (both peers agree on the final state)" : " (final state not confirmed by the opponent)")
    << ": " << s.reason << "\n";
  o << "net: " << fixed(s.bytes_out_per_s / 1000, 2) << " kB/s out, " << fixed(s.bytes_in_per_s / 1000, 2) << " kB/s in over "
    << fixed(s.seconds, 1) << " s; rtt " << fixed(s.rtt_mean_ms, 1) << " ms mean (" << fixed(s.rtt_min_ms, 1) << " to "
    << fixed(s.rtt_max_ms, 1) << ", " << s.rtt_samples << " samples); input delay " << s.input_delay_final << " frames (started "
    << s.input_delay_initial << ", range " << s.input_delay_min << " to " << s.input_delay_max << ")\n";
  o << "lockstep: " << s.stalls << " stalls (" << fixed(s.stall_ms, 0) << " ms); desyncs " << s.desyncs_detected << " detected, "
    << s.desyncs_corrected << " corrected; snapshots " << s.snapshots_sent << " sent, " << s.snapshots_received << " received";
  if (s.desyncs_corrected > 0)
    o << "; correction " << fixed(s.correction_ms_mean, 1) << " ms mean, " << fixed(s.correction_ms_max, 1) << " ms max, "
      << fixed(s.correction_frames_mean, 1) << " frames";
  o << "\nplanner: " << s.plans << " frames planned (" << fixed(s.plan_ms_mean, 1) << " ms mean), " << s.skips
    << " sent as the shifted previous plan\n";
  if (s.spectators_served > 0) {
    double sum = 0, lo = 1e300, hi = 0;
    for (const SpectatorServed& v : s.spectators) {
      sum += v.upload_bytes_per_s;
      lo = std::min(lo, v.upload_bytes_per_s);
      hi = std::max(hi, v.upload_bytes_per_s);
    }
    const double n = double(std::max<std::size_t>(1, s.spectators.size()));
    o << "spectators: " << s.spectators_served << " served (" << s.spectators_most << " at once at most), "
      << s.spectators_dropped << " dropped for falling behind, " << s.spectator_resyncs << " re-snapshotted, "
      << s.spectator_ignored << " messages ignored; upload per spectator " << fixed(sum / n / 1000, 2) << " kB/s mean ("
      << fixed(lo / 1000, 2) << " to " << fixed(hi / 1000, 2) << ") of stream payload\n";
  }
  return o.str();
}

nlohmann::ordered_json summaryJson(const PeerSummary& s, const PeerOptions& p, const MatchState& end, const Model& model) {
  nlohmann::ordered_json spectators = nlohmann::ordered_json::array();
  for (const SpectatorServed& v : s.spectators)
    spectators.push_back({{"name", v.name},
                          {"address", v.address},
                          {"seconds", v.seconds},
                          {"upload_bytes_per_s", v.upload_bytes_per_s},
                          {"snapshots", v.snapshots},
                          {"ignored", v.ignored}});
  return {{"role", p.config.host ? "host" : "join"},
          {"frame", end.frame},
          {"hash", hashHex(end.hash(model))},
          {"score", {end.fighters[0].score, end.fighters[1].score}},
          {"end", s.end},
          {"agreed", s.agreed},
          {"reason", s.reason},
          {"opponent", s.opponent_name},
          {"opponent_address", s.opponent_address},
          {"model_hash", hashHex(model.hash())},
          {"seconds", s.seconds},
          {"bytes_in", s.bytes_in},
          {"bytes_out", s.bytes_out},
          {"bytes_in_per_s", s.bytes_in_per_s},
          {"bytes_out_per_s", s.bytes_out_per_s},
          {"rtt_ms",
           {{"mean", s.rtt_mean_ms},
            {"min", s.rtt_min_ms},
            {"max", s.rtt_max_ms},
            {"smoothed", s.rtt_last_ms},
            {"samples", s.rtt_samples}}},
          {"input_delay",
           {{"initial", s.input_delay_initial},
            {"final", s.input_delay_final},
            {"min", s.input_delay_min},
            {"max", s.input_delay_max}}},
          {"stalls", s.stalls},
          {"stall_ms", s.stall_ms},
          {"desyncs_detected", s.desyncs_detected},
          {"desyncs_corrected", s.desyncs_corrected},
          {"snapshots_sent", s.snapshots_sent},
          {"snapshots_received", s.snapshots_received},
          {"correction_latency_ms", {{"mean", s.correction_ms_mean}, {"max", s.correction_ms_max}}},
          {"correction_latency_frames", s.correction_frames_mean},
          {"planned", s.plans},
          {"skipped", s.skips},
          {"plan_ms_mean", s.plan_ms_mean},
          {"spectators_served", s.spectators_served},
          {"spectators_most", s.spectators_most},
          {"spectators_dropped", s.spectators_dropped},
          {"spectator_ignored", s.spectator_ignored},
          {"spectator_resyncs", s.spectator_resyncs},
          {"spectators", spectators},
          {"desync_log", s.desync_log}};
}

int exitCode(const PeerSummary& s) {
  if (!s.started) return s.end == "quit" ? 130 : 5;
  if (s.end == "quit" && s.reason == "interrupted") return 130;
  if ((s.end == "match_over" || s.end == "frame_limit") && s.agreed) return 0;
  return 6;
}

// A join by match code that got no answer: the host's router may forward nothing, and then
// only the code exchange gets through.
void codeHint(const PeerOptions& p, const PeerSummary& s) {
  if (p.config.host || p.join_code.empty() || !p.config.peer_code.empty() || s.end == "refused" || s.end == "quit") return;
  std::fprintf(
      stderr,
      "kumite join: if the host's router forwards nothing, run  kumite join %s --code-out  and send the host the code it "
      "prints (README, \"Playing over the internet\")\n",
      p.join_code.c_str());
}

// The headless pump: real time at the game speed, the network serviced every millisecond.
int runHeadlessPeer(const Model& model, const PeerOptions& p, const PeerSessionConfig& config, StreamOutputs* outputs) {
  // SIGINT and SIGTERM are taken by polling, not by a handler: a Ctrl-C still says goodbye and
  // saves the record. Blocked before any thread starts, so every thread inherits the mask.
  const sigset_t stop = blockStopSignals();
  const char* who = p.config.host ? "host" : "join";
  PeerSession session(model, config);
  auto last = std::chrono::steady_clock::now();
  auto next_status = last;
  while (!session.finished()) {
    if (takeStopSignal(stop)) session.quit("interrupted");
    const auto now = std::chrono::steady_clock::now();
    session.update(std::chrono::duration<double>(now - last).count());
    last = now;
    printEvents(session, who, p.quiet);
    if (p.status_interval_ms > 0 && now >= next_status) {
      next_status = now + std::chrono::milliseconds(p.status_interval_ms);
      const SessionStatus st = session.status();
      std::fprintf(stderr, "kumite %s: status frame=%u rtt_ms=%.2f delay=%d waiting=%d stalls=%d desyncs=%d\n", who,
                   session.current().frame, st.rtt_ms, st.input_delay, st.waiting ? 1 : 0, st.stalls, st.desyncs);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  printEvents(session, who, p.quiet);
  if (outputs) outputs->finish();
  const PeerSummary s = session.summary();
  const MatchState& end = session.current();
  if (!s.started) {
    if (p.quiet) std::fprintf(stderr, "kumite %s: %s\n", who, s.reason.c_str());  // else it was logged already
    codeHint(p, s);
    return exitCode(s);
  }
  std::cout << summaryText(s);
  if (!p.json.empty()) writeJson(p.json, summaryJson(s, p, end, model));
  std::printf("frame=%u hash=%s score=%d:%d\n", end.frame, hashHex(end.hash(model)).c_str(), end.fighters[0].score,
              end.fighters[1].score);
  std::fflush(stdout);
  return exitCode(s);
}

}  // namespace

ModeEnd runPeer(const std::vector<std::string>& args) {
  const bool host = args.front() == "host";
  const po::options_description opts = commonOptions(host);
  po::variables_map vm;
  const PeerOptions p = parsePeer(args, opts, host, vm);
  if (vm.count("help")) {
    std::cout << (host ? "usage: kumite host [--port P] [--peer CODE] [options]\n"
                       : "usage: kumite join HOST[:PORT] [options]\n       kumite join CODE [--code-out] [options]\n")
              << "\n"
              << opts
              << "\nIn a window the window's own options also apply (--size, --palette, --swap-buttons, --mute, --no-hud,\n"
                 "--script FILE, --screenshot PATH: written when the window closes after --frames).\n"
                 "Behind a home router: the host asks the router to forward its port and prints what to tell the\n"
                 "friend (an address and a match code); where nothing can be forwarded, the joiner runs\n"
                 "'kumite join CODE --code-out' and the host 'kumite host --peer THEIR-CODE' (README, \"Playing over\n"
                 "the internet\"). KUMITE_NO_DISCOVERY=1 in the environment: no port mapping and no STUN unless\n"
                 "--stun is given (the test suite sets it: both send packets beyond this machine).\n"
                 "Headless peers end with the line: frame=<N> hash=<16 hex digits> score=<a>:<b>\n"
                 "exit codes: 0 match ended in agreement, 2 bad command line, 3 bad data, 4 no display,\n"
                 "            5 handshake failed (refused or unreachable), 6 ended by a fault, 130 interrupted\n";
    return ModeEnd(0);
  }
  const Model model = loadModelFrom(vm);
  blockStopSignals();  // before the publisher's thread starts, so it inherits the mask
  // --publish: the hub's delayed stream goes to Redis; declared before the session, which
  // feeds it, so it outlives it.
  std::unique_ptr<StreamOutputs> outputs;
  PeerSessionConfig config = p.config;
  if (host && vm.count("publish")) {
    outputs = std::make_unique<StreamOutputs>(
        model, StreamOutputsConfig::publishing(vm["publish"].as<std::string>(), "kumite host", p.quiet));
    config.delayed_stream = outputs.get();
  }
  if (p.headless) return ModeEnd(runHeadlessPeer(model, p, config, outputs.get()));
#if KUMITE_HAS_CLIENT
  // The window keeps every match in the replays folder (README, "Replays").
  if (const auto folder = replayFolder()) config.replay_folder = folder->string();
  const char* who = host ? "host" : "join";
  const sigset_t stop = blockStopSignals();
  std::unique_ptr<PeerSession> session;
  std::unique_ptr<LoggedSession> logged;
  ModeEnd window;
  bool interrupted = false;
  try {
    window = client::runSessionWindow(
        p.window_args,
        [&]() -> Session& {
          session = std::make_unique<PeerSession>(model, config);
          logged = std::make_unique<LoggedSession>(*session, who, [&stop] {
            if (takeStopSignal(stop)) throw Interrupted{};
          });
          return *logged;
        },
        host ? "the joiner" : "the host",
        // With --frames the window closes once the match has ended (the final state agreed or
        // given up on) and the goodbye is done, like a headless peer.
        [&] { return p.config.stop_frame > 0 && session->finished(); }, p.config.record_path);
  } catch (const Interrupted&) {
    interrupted = true;
    window = ModeEnd(130);
  }
  if (!session) return window;
  session->quit(interrupted ? "interrupted" : "the player closed the window");
  while (!session->finished()) {
    session->update(0);
    logged->pollEvents();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  logged->pollEvents();
  if (outputs) outputs->finish();
  const PeerSummary s = session->summary();
  if (!s.started) codeHint(p, s);
  if (s.started) std::cout << summaryText(s);
  if (!p.json.empty() && s.started) writeJson(p.json, summaryJson(s, p, session->current(), model));
  if (window.code == 0 && !s.started) window.code = exitCode(s);
  return window;
#else
  throw UsageError("this build has no window: use --headless --ai LEVEL");
#endif
}

}  // namespace kumite::app
