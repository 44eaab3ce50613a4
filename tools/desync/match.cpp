// kumite-desync match: two peers as real processes (`kumite host/join --headless`) over
// 127.0.0.1, with the fault script carried out by the harness: the path through
// kumite-netcond (latency, jitter, loss, duplication, reordering, blackouts on SIGUSR1/2),
// freezes (SIGSTOP/SIGCONT), kills (SIGKILL), and drifts injected by the peers themselves
// (--debug-perturb FIELD:EPS:FRAME). It reads both peers' status and desync lines as they
// come, then checks what must hold (match_checks.cpp), prints each check with its figure,
// and exits non-zero on any failure.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <regex>
#include <signal.h>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "common.h"
#include "kumite/sim/state_fields.h"
#include "match_run.h"
#include "process.h"
#include "verify.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace kumite::desync {
namespace {

using Clock = std::chrono::steady_clock;

std::string selfDir() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string sig(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Reads "key=value" numbers out of a status line.
std::optional<double> field(const std::string& line, const std::string& key) {
  const auto at = line.find(" " + key + "=");
  if (at == std::string::npos) return std::nullopt;
  const char* p = line.c_str() + at + key.size() + 2;
  char* end = nullptr;
  const double v = std::strtod(p, &end);
  if (end == p) return std::nullopt;
  return v;
}

struct Options {
  FaultScript script;
  std::uint32_t frames = 0;
  std::uint64_t seed = 1;
  std::array<std::string, 2> binaries;
  std::string netcond;
  int ai = 1, generations = 1, threads = 1, hash_interval = 30, timeout_ms = 5000;
  double stall_bound_ms = 1500;
  bool no_snapshots = false, progress = false, keep = false;
  std::string work_dir, dump_dir, data;
};

// The harness's side of one run: the processes, what they said, and the faults' schedule.
class Runner {
 public:
  Runner(const Options& o, const Model& model) : o_(o), model_(model) {
    run_.script = o.script;
    run_.frames = o.frames;
    run_.hash_interval = static_cast<std::uint32_t>(o.hash_interval);
    run_.seed = o.seed;
    run_.no_snapshots = o.no_snapshots;
    run_.stall_bound_ms = o.stall_bound_ms;
    run_.timeout_ms = o.timeout_ms;
    run_.binaries = o.binaries;
    run_.dump_dir = o.dump_dir;
  }

  MatchRun run() {
    startHost();
    const std::uint16_t host_port = waitForPort();
    std::uint16_t join_port = host_port;
    if (needsConditioner()) join_port = startConditioner(host_port);
    startJoiner(join_port);
    pump();
    return run_;
  }

 private:
  bool needsConditioner() const {
    if (!o_.script.net.clean()) return true;
    for (const TimedFault& t : o_.script.timed)
      if (t.kind == TimedFault::Kind::Blackout) return true;
    return false;
  }

  std::vector<std::string> peerArgs(PeerRole r) {
    const std::string who = roleName(r);
    std::vector<std::string> a = {o_.binaries[static_cast<std::size_t>(r)], r == PeerRole::Host ? "host" : "join"};
    if (r == PeerRole::Join) a.push_back("127.0.0.1:" + std::to_string(join_target_));
    for (const std::string& x :
         {std::string("--headless"), std::string("--ai"), std::to_string(o_.ai), std::string("--generations"),
          std::to_string(o_.generations), std::string("--threads"), std::to_string(o_.threads), std::string("--name"), who,
          std::string("--frames"), std::to_string(o_.frames), std::string("--timeout-ms"), std::to_string(o_.timeout_ms),
          std::string("--status-interval"), std::string("100"), std::string("--stun"), std::string("none")})
      a.push_back(x);
    // Nothing leaves the machine: no STUN server, and the host asks no router for a mapping.
    if (r == PeerRole::Host) a.push_back("--no-port-mapping");
    run_.ends[static_cast<std::size_t>(r)].json_path = (fs::path(o_.work_dir) / (who + ".json")).string();
    run_.ends[static_cast<std::size_t>(r)].record_path = (fs::path(o_.work_dir) / (who + ".kmr")).string();
    for (const std::string& x : {std::string("--json"), run_.ends[static_cast<std::size_t>(r)].json_path, std::string("--record"),
                                 run_.ends[static_cast<std::size_t>(r)].record_path, std::string("--dump-dir"), o_.dump_dir})
      a.push_back(x);
    if (r == PeerRole::Host) {
      for (const std::string& x :
           {std::string("--port"), std::string("0"), std::string("--bind"), std::string("127.0.0.1"), std::string("--seed"),
            std::to_string(o_.seed), std::string("--hash-interval"), std::to_string(o_.hash_interval)})
        a.push_back(x);
      if (o_.no_snapshots) a.push_back("--debug-no-snapshots");
    }
    for (const PerturbFault& p : o_.script.perturbs) {
      if (p.peer != r) continue;
      FaultScript one;
      one.perturbs = {p};
      for (std::uint32_t f : one.perturbFrames(r, o_.frames)) {
        char eps[40];
        std::snprintf(eps, sizeof eps, "%.17g", p.eps);
        a.push_back("--debug-perturb");
        a.push_back(p.field + ":" + eps + ":" + std::to_string(f));
      }
    }
    if (!o_.data.empty()) {
      a.push_back("--data");
      a.push_back(o_.data);
    }
    return a;
  }

  void startHost() {
    host_ = std::make_unique<ChildProcess>("host", peerArgs(PeerRole::Host), (fs::path(o_.work_dir) / "host.log").string());
    launched_ = Clock::now();
  }

  // The host says which port it got: "waiting for a joiner on UDP port P".
  std::uint16_t waitForPort() {
    static const std::regex port_re("UDP port ([0-9]+)");
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (Clock::now() < deadline) {
      for (const ChildLine& l : host_->readLines()) {
        take(PeerRole::Host, l);
        std::smatch m;
        if (std::regex_search(l.text, m, port_re)) return static_cast<std::uint16_t>(std::stoi(m[1]));
      }
      if (host_->poll())
        throw std::runtime_error("the host exited (code " + std::to_string(*host_->exitCode()) +
                                 ") before listening: " + tail(PeerRole::Host));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    throw std::runtime_error("the host never said which port it listens on: " + tail(PeerRole::Host));
  }

  std::uint16_t startConditioner(std::uint16_t host_port) {
    const NetFaults& n = o_.script.net;
    std::vector<std::string> a = {o_.netcond,
                                  "--listen",
                                  "0",
                                  "--forward",
                                  "127.0.0.1:" + std::to_string(host_port),
                                  "--latency",
                                  fixed(n.latency_ms, 3),
                                  "--jitter",
                                  fixed(n.jitter_ms, 3),
                                  "--loss",
                                  fixed(n.loss, 6),
                                  "--duplicate",
                                  fixed(n.duplicate, 6),
                                  "--reorder",
                                  fixed(n.reorder, 6),
                                  "--seed",
                                  std::to_string(o_.seed)};
    netcond_ = std::make_unique<ChildProcess>("netcond", a, (fs::path(o_.work_dir) / "netcond.log").string());
    static const std::regex re("listening on [0-9.]+:([0-9]+)");
    const auto deadline = Clock::now() + std::chrono::seconds(20);
    while (Clock::now() < deadline) {
      for (const ChildLine& l : netcond_->readLines()) {
        std::smatch m;
        if (std::regex_search(l.text, m, re)) return static_cast<std::uint16_t>(std::stoi(m[1]));
      }
      if (netcond_->poll())
        throw std::runtime_error("kumite-netcond exited before listening (see " + o_.work_dir + "/netcond.log)");
      for (const ChildLine& l : host_->readLines()) take(PeerRole::Host, l);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    throw std::runtime_error("kumite-netcond never said which port it listens on");
  }

  void startJoiner(std::uint16_t port) {
    join_target_ = port;
    join_ = std::make_unique<ChildProcess>("join", peerArgs(PeerRole::Join), (fs::path(o_.work_dir) / "join.log").string());
  }

  double sinceStart(Clock::time_point t) const { return started_ ? std::chrono::duration<double>(t - *started_).count() : 0.0; }

  std::string tail(PeerRole r) const { return run_.ends[static_cast<std::size_t>(r)].last_stderr; }

  // One line of a peer.
  void take(PeerRole r, const ChildLine& l) {
    PeerEnd& end = run_.ends[static_cast<std::size_t>(r)];
    static const std::regex final_re("^frame=([0-9]+) hash=([0-9a-f]{16}) score=");
    std::smatch m;
    if (!l.err) {
      if (std::regex_search(l.text, m, final_re)) {
        end.final_frame = static_cast<std::uint32_t>(std::stoul(m[1]));
        end.final_hash = m[2];
        end.final_line = l.text;
      }
      return;
    }
    const std::string& t = l.text;
    if (t.find(": status ") == std::string::npos) {
      end.last_stderr += t + "\n";
      if (end.last_stderr.size() > 2000) end.last_stderr.erase(0, end.last_stderr.size() - 2000);
    }
    if (!started_ && t.find("match started") != std::string::npos) {
      started_ = l.at;
      run_.started = true;
    }
    const double at = sinceStart(l.at);
    if (!end.lost_t && t.find("the opponent stopped answering") != std::string::npos) end.lost_t = at;
    if (t.find(": status ") != std::string::npos) {
      StatusSample s;
      s.t = at;
      s.frame = static_cast<std::uint32_t>(field(t, "frame").value_or(0));
      s.rtt_ms = field(t, "rtt_ms").value_or(0);
      s.delay = static_cast<int>(field(t, "delay").value_or(0));
      s.waiting = field(t, "waiting").value_or(0) != 0;
      s.stalls = static_cast<int>(field(t, "stalls").value_or(0));
      s.desyncs = static_cast<int>(field(t, "desyncs").value_or(0));
      if (started_) run_.status[static_cast<std::size_t>(r)].push_back(s);
      if (r == PeerRole::Host) host_frame_ = s.frame;
      return;
    }
    static const std::regex detect_re("desync at frame ([0-9]+)");
    static const std::regex fixed_re("desync of frame ([0-9]+) corrected at frame [0-9]+ \\(([0-9]+) ms\\)");
    if (std::regex_search(t, m, fixed_re)) {
      const auto frame = static_cast<std::uint32_t>(std::stoul(m[1]));
      for (DesyncEvent& d : run_.desyncs)
        if (d.peer == r && d.frame == frame && !d.corrected_t) {
          d.corrected_t = at;
          d.correction_ms = std::stod(m[2]);
        }
      return;
    }
    if (std::regex_search(t, m, detect_re)) {
      DesyncEvent d;
      d.peer = r;
      d.frame = static_cast<std::uint32_t>(std::stoul(m[1]));
      d.t = at;
      d.text = t;
      run_.desyncs.push_back(d);
    }
  }

  ChildProcess* peer(PeerRole r) { return r == PeerRole::Host ? host_.get() : join_.get(); }

  void carryOutFaults(double now) {
    for (std::size_t i = 0; i < o_.script.timed.size(); ++i) {
      const TimedFault& f = o_.script.timed[i];
      FaultEvent& e = fault_events_[i];
      if (!e.done && now >= f.at_s) {
        e.done = true;
        e.start_t = now;
        if (f.kind == TimedFault::Kind::Blackout)
          netcond_->signal(SIGUSR1);
        else if (f.kind == TimedFault::Kind::Freeze)
          peer(f.peer)->signal(SIGSTOP);
        else
          peer(f.peer)->signal(SIGKILL);
        if (f.kind == TimedFault::Kind::Kill) e.end_t = now;
        log("fault: " + e.what + " at " + fixed(now, 2) + " s");
      }
      if (e.done && !ended_[i] && f.kind != TimedFault::Kind::Kill && now >= e.start_t + f.for_s) {
        ended_[i] = true;
        e.end_t = now;
        if (f.kind == TimedFault::Kind::Blackout)
          netcond_->signal(SIGUSR2);
        else
          peer(f.peer)->signal(SIGCONT);
        log("fault: " + e.what + " ends at " + fixed(now, 2) + " s");
      }
    }
  }

  void log(const std::string& s) {
    if (o_.progress) std::fprintf(stderr, "\rmatch: %s%s\n", s.c_str(), "                    ");
  }

  void pump() {
    for (const TimedFault& f : o_.script.timed) {
      FaultEvent e;
      e.what = f.kind == TimedFault::Kind::Blackout
                   ? "blackout"
                   : std::string(f.kind == TimedFault::Kind::Freeze ? "freeze " : "kill ") + roleName(f.peer);
      fault_events_.push_back(e);
      ended_.push_back(false);
    }
    // The whole run is bounded: the match's own time, every fault's, the timeouts, a margin.
    double bound_s = 90 + o_.frames / 30.0 * 2 + 3 * o_.timeout_ms / 1000.0;
    for (const TimedFault& f : o_.script.timed) bound_s += f.for_s;
    const auto deadline = Clock::now() + std::chrono::duration<double>(bound_s);
    app::Progress progress("match frames", o_.frames, o_.progress);
    for (;;) {
      for (PeerRole r : {PeerRole::Host, PeerRole::Join})
        for (const ChildLine& l : peer(r)->readLines()) take(r, l);
      if (netcond_) netcond_->readLines();
      const auto now = Clock::now();
      if (started_) carryOutFaults(sinceStart(now));
      progress.update(std::min<std::uint64_t>(host_frame_, o_.frames));
      bool all_done = true;
      for (PeerRole r : {PeerRole::Host, PeerRole::Join}) {
        PeerEnd& end = run_.ends[static_cast<std::size_t>(r)];
        if (peer(r)->poll()) {
          if (!end.exit_code) {
            end.exit_code = peer(r)->exitCode();
            end.ended_t = sinceStart(now);
          }
        } else {
          all_done = false;
        }
      }
      if (all_done) break;
      if (now > deadline) {
        for (PeerRole r : {PeerRole::Host, PeerRole::Join}) {
          peer(r)->signal(SIGCONT);
          peer(r)->signal(SIGKILL);
        }
        log("the run took longer than its bound of " + fixed(bound_s, 0) + " s: both peers killed");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    progress.finish();
    for (PeerRole r : {PeerRole::Host, PeerRole::Join})
      for (const ChildLine& l : peer(r)->readLines()) take(r, l);
    if (netcond_) {
      netcond_->signal(SIGTERM);
      for (int i = 0; i < 200 && !netcond_->poll(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    run_.faults = fault_events_;
    double last = 0;
    for (const PeerEnd& e : run_.ends) last = std::max(last, e.ended_t.value_or(0));
    run_.match_seconds = last;
  }

  const Options& o_;
  const Model& model_;
  MatchRun run_;
  std::unique_ptr<ChildProcess> host_, join_, netcond_;
  std::uint16_t join_target_ = 0;
  Clock::time_point launched_;
  std::optional<Clock::time_point> started_;
  std::uint32_t host_frame_ = 0;
  std::vector<FaultEvent> fault_events_;
  std::vector<bool> ended_;
};

nlohmann::ordered_json runJson(const MatchRun& run, const std::vector<CheckResult>& checks, const DriftReport& drift,
                               bool passed) {
  nlohmann::ordered_json j;
  j["subcommand"] = "match";
  j["faults"] = run.script.name;
  j["frames"] = run.frames;
  j["seed"] = run.seed;
  j["hash_interval"] = run.hash_interval;
  j["no_snapshots"] = run.no_snapshots;
  j["peer_binaries"] = run.binaries;
  j["passed"] = passed;
  j["match_seconds"] = run.match_seconds;
  for (const CheckResult& c : checks) j["checks"].push_back({{"name", c.name}, {"passed", c.passed}, {"figure", c.figure}});
  for (const DesyncEvent& d : run.desyncs)
    j["desyncs"].push_back(
        {{"peer", roleName(d.peer)},
         {"frame", d.frame},
         {"detected_s", d.t},
         {"corrected_s", d.corrected_t ? nlohmann::ordered_json(*d.corrected_t) : nlohmann::ordered_json()},
         {"correction_ms", d.correction_ms ? nlohmann::ordered_json(*d.correction_ms) : nlohmann::ordered_json()},
         {"text", d.text}});
  for (const FaultEvent& f : run.faults)
    j["fault_events"].push_back({{"what", f.what}, {"start_s", f.start_t}, {"end_s", f.end_t}, {"done", f.done}});
  for (PeerRole r : {PeerRole::Host, PeerRole::Join}) {
    const PeerEnd& e = run.ends[static_cast<std::size_t>(r)];
    nlohmann::ordered_json p = {{"exit_code", e.exit_code ? nlohmann::ordered_json(*e.exit_code) : nlohmann::ordered_json()},
                                {"final_line", e.final_line},
                                {"record", e.record_path}};
    for (const StatusSample& s : run.status[static_cast<std::size_t>(r)])
      p["timeline"].push_back({s.t, s.frame, s.rtt_ms, s.delay, s.waiting ? 1 : 0});
    j["peers"][roleName(r)] = p;
  }
  j["timeline_columns"] = {"t_s", "frame", "rtt_ms", "input_delay", "waiting"};
  j["drift"] = {{"hash_checks", drift.hash_checks},
                {"desyncs", drift.desyncs},
                {"position_mm", drift.position_mm},
                {"velocity_mm_s", drift.velocity_mm_s},
                {"correction_ms", drift.correction_ms}};
  return j;
}

}  // namespace

int runMatch(const std::vector<std::string>& args) {
  po::options_description o("kumite-desync match: two real peers over 127.0.0.1 with a seeded fault script");
  o.add_options()("help,h", "show this help")("preset", po::value<std::string>()->value_name("NAME"),
                                              "a named fault script (see below; default: clean)")(
      "faults", po::value<std::string>()->value_name("FILE"), "a fault script file (see the README for its statements)")(
      "frames", po::value<long long>()->value_name("N"), "frames to play (default: the script's, else 600)")(
      "seed", po::value<unsigned long long>()->value_name("S"),
      "seed of the match and the conditioner (default: the script's, else 1)")(
      "peer-binary", po::value<std::vector<std::string>>()->value_name("PATH"),
      "the kumite program of the host, then of the joiner (once: both; default: kumite next to this program)")(
      "netcond", po::value<std::string>()->value_name("PATH"), "the kumite-netcond program (default: next to this program)")(
      "ai", po::value<int>()->default_value(1)->value_name("LEVEL"), "both peers' AI level (1-3)")(
      "generations", po::value<int>()->default_value(1)->value_name("N"), "planner generations per frame (1 keeps a run cheap)")(
      "threads", po::value<int>()->default_value(1)->value_name("N"), "planner threads per peer")(
      "hash-interval", po::value<int>()->default_value(30)->value_name("H"), "frames between hash checks")(
      "timeout-ms", po::value<int>()->default_value(5000)->value_name("MS"), "the peers' timeout for a silent opponent")(
      "stall-bound-ms", po::value<double>()->default_value(1500)->value_name("MS"),
      "the longest stall allowed outside faults (a fault's own duration is added to stalls it overlaps)")(
      "no-snapshots", "harness-only: the host sends no snapshots, so a desync stays uncorrected (shows the checks failing)")(
      "work-dir", po::value<std::string>()->value_name("DIR"),
      "where logs, records and JSON go (default: a temporary folder, kept on failure)")(
      "dump-dir", po::value<std::string>()->value_name("DIR"),
      "where the peers write both states at every desync (default: WORK/dumps)")(
      "svg", po::value<std::string>()->value_name("FILE"), "draw the run's timeline to FILE");
  addReportOptions(o);
  app::addDataOption(o);
  const auto vm = app::parseArgs(args, o);
  if (vm.count("help")) {
    std::cout << o << "\npresets:\n";
    for (const std::string& n : presetNames()) {
      const std::string t = presetScript(n);
      std::cout << "  " << n << ": " << t.substr(t.find(':') + 2, t.find('\n') - t.find(':') - 2) << "\n";
    }
    std::cout << "\nExit 0 when every check passed, 1 when one failed.\n";
    return 0;
  }
  if (vm.count("preset") && vm.count("faults")) throw app::UsageError("give --preset NAME or --faults FILE, not both");
  Options opt;
  try {
    if (vm.count("faults")) {
      const std::string path = vm["faults"].as<std::string>();
      std::ifstream in(path);
      if (!in) throw app::UsageError("--faults: cannot read " + path);
      std::stringstream text;
      text << in.rdbuf();
      opt.script = parseFaultScript(text.str(), path);
    } else {
      const std::string name = vm.count("preset") ? vm["preset"].as<std::string>() : "clean";
      const std::string text = presetScript(name);
      if (text.empty()) {
        std::string all;
        for (const std::string& n : presetNames()) all += (all.empty() ? "" : ", ") + n;
        throw app::UsageError("--preset: no preset called '" + name + "' (" + all + ")");
      }
      opt.script = parseFaultScript(text, name);
    }
  } catch (const std::invalid_argument& e) {
    throw app::UsageError(std::string("fault script: ") + e.what());
  }
  const Model model = app::loadModelFrom(vm);
  for (const PerturbFault& p : opt.script.perturbs) {
    try {
      parseFieldPerturbation(p.field + ":1:1", model, true);
    } catch (const std::invalid_argument& e) {
      throw app::UsageError(std::string("fault script: ") + e.what());
    }
  }
  opt.frames = opt.script.frames.value_or(600);
  if (vm.count("frames")) {
    const long long n = vm["frames"].as<long long>();
    if (n < 1 || n > 10'000'000) throw app::UsageError("--frames must be 1 to 10000000");
    opt.frames = static_cast<std::uint32_t>(n);
  }
  opt.seed = vm.count("seed") ? vm["seed"].as<unsigned long long>() : opt.script.seed.value_or(1);
  const std::string dir = selfDir();
  std::vector<std::string> bins =
      vm.count("peer-binary") ? vm["peer-binary"].as<std::vector<std::string>>() : std::vector<std::string>{};
  if (bins.size() > 2) throw app::UsageError("--peer-binary is given once (both peers) or twice (host, then joiner)");
  if (bins.empty()) bins.push_back((fs::path(dir) / "kumite").string());
  if (bins.size() == 1) bins.push_back(bins[0]);
  for (std::string& b : bins) {
    b = fs::absolute(b).string();
    if (::access(b.c_str(), X_OK) != 0) throw app::UsageError("--peer-binary: " + b + " is not an executable program");
  }
  opt.binaries = {bins[0], bins[1]};
  opt.netcond = vm.count("netcond") ? vm["netcond"].as<std::string>() : (fs::path(dir) / "kumite-netcond").string();
  opt.ai = vm["ai"].as<int>();
  opt.generations = vm["generations"].as<int>();
  opt.threads = vm["threads"].as<int>();
  opt.hash_interval = vm["hash-interval"].as<int>();
  opt.timeout_ms = vm["timeout-ms"].as<int>();
  opt.stall_bound_ms = vm["stall-bound-ms"].as<double>();
  if (opt.ai < 1 || opt.ai > 3) throw app::UsageError("--ai must be 1, 2 or 3");
  if (opt.generations < 1 || opt.generations > 64) throw app::UsageError("--generations must be 1 to 64");
  if (opt.threads < 1 || opt.threads > 256) throw app::UsageError("--threads must be 1 to 256");
  if (opt.hash_interval < 1 || opt.hash_interval > 3000) throw app::UsageError("--hash-interval must be 1 to 3000");
  if (opt.timeout_ms < 200 || opt.timeout_ms > 600000) throw app::UsageError("--timeout-ms must be 200 to 600000");
  if (!(opt.stall_bound_ms > 0)) throw app::UsageError("--stall-bound-ms must be above 0");
  opt.no_snapshots = vm.count("no-snapshots") > 0;
  opt.progress = showProgress(vm);
  if (vm.count("data")) opt.data = fs::absolute(vm["data"].as<std::string>()).string();
  const bool temp_work = !vm.count("work-dir");
  if (temp_work) {
    std::string tmpl = (fs::temp_directory_path() / "kumite-desync-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary folder");
    opt.work_dir = tmpl;
  } else {
    opt.work_dir = fs::absolute(vm["work-dir"].as<std::string>()).string();
    fs::create_directories(opt.work_dir);
  }
  opt.dump_dir = vm.count("dump-dir") ? fs::absolute(vm["dump-dir"].as<std::string>()).string()
                                      : (fs::path(opt.work_dir) / "dumps").string();
  fs::create_directories(opt.dump_dir);

  // SIGINT/SIGTERM are left to their default: the children are killed by the destructors
  // only on a normal exit, so the harness blocks them and polls instead.
  std::cout << "match: " << opt.script.name << ", " << opt.frames << " frames, seed " << opt.seed
            << (opt.no_snapshots ? ", host snapshots OFF" : "") << "\n";
  if (opt.binaries[0] != opt.binaries[1]) std::cout << "  host: " << opt.binaries[0] << "\n  join: " << opt.binaries[1] << "\n";
  MatchRun run;
  {
    Runner runner(opt, model);
    run = runner.run();
  }
  const std::vector<CheckResult> checks = checkRun(run, model);
  const DriftReport drift = driftReport(run, model);
  bool passed = true;
  for (const CheckResult& c : checks) {
    std::cout << (c.passed ? "  ok    " : "  FAIL  ") << c.name << ": " << c.figure << "\n";
    passed &= c.passed;
  }
  if (drift.desyncs > 0 || run.script.expect_desyncs) {
    std::cout << "  drift: " << drift.desyncs << " desyncs in " << drift.hash_checks << " hash checks";
    if (!drift.position_mm.empty())
      std::cout << "; at detection up to " << sig(percentile(drift.position_mm, 100)) << " mm (median "
                << sig(percentile(drift.position_mm, 50)) << ") and " << sig(percentile(drift.velocity_mm_s, 100))
                << " mm/s (median " << sig(percentile(drift.velocity_mm_s, 50)) << ")";
    if (!drift.correction_ms.empty())
      std::cout << "; correction latency p50 " << fixed(percentile(drift.correction_ms, 50), 0) << " ms, p90 "
                << fixed(percentile(drift.correction_ms, 90), 0) << " ms, max " << fixed(percentile(drift.correction_ms, 100), 0)
                << " ms";
    std::cout << "\n";
  }
  for (PeerRole r : {PeerRole::Host, PeerRole::Join})
    if (!run.ends[static_cast<std::size_t>(r)].final_line.empty())
      std::cout << "  " << roleName(r) << ": " << run.ends[static_cast<std::size_t>(r)].final_line << "\n";
  if (vm.count("svg")) app::writeFile(vm["svg"].as<std::string>(), timelineSvg(run));
  writeJsonIfAsked(vm, runJson(run, checks, drift, passed));
  std::cout << (passed ? "passed" : "FAILED") << ": " << checks.size() << " checks, " << run.desyncs.size() << " desync reports, "
            << fixed(run.match_seconds, 1) << " s of match";
  if (!passed || !temp_work) std::cout << "; logs, records and dumps in " << opt.work_dir;
  std::cout << "\n";
  if (passed && temp_work) fs::remove_all(opt.work_dir);
  return passed ? kPassed : kFailed;
}

}  // namespace kumite::desync
