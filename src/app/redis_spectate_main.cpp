#include "redis_spectate_main.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli.h"
#include "game/redis_url.h"
#include "kumite/game/redis_spectator_session.h"
#include "kumite/sim/hash.h"
#include "session_runner.h"
#include "stream_outputs.h"
#if KUMITE_HAS_CLIENT
#include "spectator_window.h"
#endif

namespace po = boost::program_options;

namespace kumite::app {
namespace {

struct RedisSpectateOptions {
  RedisSpectatorConfig config;
  bool headless = false, quiet = false;
  std::uint32_t stop_frame = 0;  // leave after this frame (0: at the end of the match)
  std::string json;
  std::vector<std::string> window_args;
};

po::options_description redisSpectateOptions() {
  po::options_description o("kumite spectate redis://HOST[:PORT]/MATCH: watch a match published to Redis");
  o.add_options()("help,h", "show this help")("headless", "no window: follow the match and print its final line")(
      "from-start", "watch from frame 0 instead of the stream's latest snapshot")(
      "stall-ms", po::value<int>()->default_value(3000)->value_name("MS"), "say the stream stalled after MS ms with nothing new")(
      "timeout-ms", po::value<int>()->default_value(30000)->value_name("MS"),
      "give up after MS ms without anything new (0: never)")("frames", po::value<long long>()->value_name("N"),
                                                             "leave after frame N (default: at the end of the match)")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the end-of-run numbers as JSON to FILE")(
      "quiet", "headless: no log lines on stderr");
  addPublishOption(o, "the match as you watch it (re-publishing it to another stream)");
  addRecordOption(o, "the match as you watch it");
  addDataOption(o);
  return o;
}

std::string summaryText(const RedisSpectatorSummary& s, const std::string& url) {
  std::ostringstream o;
  o << "end: " << s.end << (s.complete ? " (watched to the end" : " (not watched to the end")
    << (s.agreed ? ", the players agreed on the final state)" : ")") << ": " << s.reason << "\n";
  o << "watched: " << s.names[0] << " (host) against " << s.names[1] << " on " << url << " from frame " << s.first_frame
    << " for " << s.seconds << " s\n";
  o << "stream: " << s.entries << " entries read, " << s.refused << " refused; stalled " << s.stalls << " times, Redis lost "
    << s.outages << " times\n";
  o << "hash checks: " << s.hashes_checked << " against the players', " << s.desyncs << " differed\n";
  return o.str();
}

nlohmann::ordered_json summaryJson(const RedisSpectatorSummary& s, const MatchState& end, const Model& model,
                                   const std::string& url) {
  return {{"role", "spectate"},
          {"source", url},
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
          {"entries", s.entries},
          {"refused", s.refused},
          {"stalls", s.stalls},
          {"outages", s.outages},
          {"hashes_checked", s.hashes_checked},
          {"desyncs", s.desyncs}};
}

// Headless: follows the stream, the log on stderr, the summary and the final line on stdout.
int runHeadless(const Model& model, const RedisSpectateOptions& p, StreamOutputs* outputs) {
  // A stop signal ends the run cleanly (summary, record, final line), never mid-write.
  const sigset_t stop = blockStopSignals();
  RedisSpectatorSession session(model, p.config);
  bool stopped = false, interrupted = false;
  auto last = std::chrono::steady_clock::now();
  while (!session.finished()) {
    if (takeStopSignal(stop)) {
      interrupted = true;
      session.quit("interrupted");
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    session.update(std::chrono::duration<double>(now - last).count());
    last = now;
    printEvents(session, "spectate", p.quiet);
    if (p.stop_frame > 0 && session.current().frame >= p.stop_frame && !session.finished()) {
      stopped = true;
      session.quit("left after frame " + std::to_string(session.current().frame));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  printEvents(session, "spectate", p.quiet);
  if (outputs) outputs->finish();
  const RedisSpectatorSummary s = session.summary();
  const MatchState& end = session.current();
  if (!s.started) {
    std::fprintf(stderr, "kumite spectate: %s\n", s.reason.c_str());
    return interrupted ? 130 : 5;
  }
  std::cout << summaryText(s, p.config.url);
  if (!p.json.empty()) writeJson(p.json, summaryJson(s, end, model, p.config.url));
  std::printf("frame=%u hash=%s score=%d:%d\n", end.frame, hashHex(end.hash(model)).c_str(), end.fighters[0].score,
              end.fighters[1].score);
  std::fflush(stdout);
  if (interrupted) return 130;
  return s.complete || stopped ? 0 : 6;
}

}  // namespace

bool isRedisSpectate(const std::vector<std::string>& args) {
  if (args.empty() || args.front() != "spectate") return false;
  // The address watched, not the one --publish writes to.
  for (std::size_t i = 1; i < args.size(); ++i)
    if (isRedisUrl(args[i]) && args[i - 1] != "--publish") return true;
  return false;
}

ModeEnd runRedisSpectate(const std::vector<std::string>& args) {
  po::options_description opts = redisSpectateOptions();
  po::options_description all = opts;
  all.add_options()("address", po::value<std::string>(), "redis://HOST[:PORT]/MATCH");
  po::positional_options_description pos;
  pos.add("address", 1);
  std::vector<std::string> own, window;
  splitWindowArgs(std::vector<std::string>(args.begin() + 1, args.end()), own, window);
  const auto vm = parseArgs(own, all, &pos);
  if (vm.count("help")) {
    std::cout << "usage: kumite spectate redis://HOST[:PORT]/MATCH [--headless] [options]\n\n"
              << opts
              << "\nReads the stream kumite:MATCH (a primary or any replica) from its latest snapshot, or from\n"
                 "frame 0 with --from-start. In a window the window's own options also apply (--size, --palette,\n"
                 "--mute, --no-hud, --script FILE, --screenshot PATH: written when the window closes after --frames).\n"
                 "Headless spectators end with the players' line: frame=<N> hash=<16 hex digits> score=<a>:<b>\n"
                 "exit codes: 0 watched to the end (or to --frames), 2 bad command line, 3 bad data, 4 no display,\n"
                 "            5 not a match stream or nothing came, 6 the stream was lost before the end, 130 interrupted\n";
    return ModeEnd(0);
  }
  RedisSpectateOptions p;
  if (!vm.count("address")) throw UsageError("kumite spectate needs a stream: kumite spectate redis://HOST[:PORT]/MATCH");
  p.config.url = vm["address"].as<std::string>();
  RedisTarget source;
  try {
    source = parseRedisUrl(p.config.url);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  p.headless = vm.count("headless") > 0;
  p.window_args = window;
  if (p.headless && !window.empty()) throw UsageError(window.front() + " is a window option; --headless has no window");
  p.config.from_start = vm.count("from-start") > 0;
  p.config.stall_ms = vm["stall-ms"].as<int>();
  if (p.config.stall_ms < 100 || p.config.stall_ms > 600000) throw UsageError("--stall-ms must be 100 to 600000");
  p.config.timeout_ms = vm["timeout-ms"].as<int>();
  if (p.config.timeout_ms != 0 && (p.config.timeout_ms < 200 || p.config.timeout_ms > 86'400'000))
    throw UsageError("--timeout-ms must be 0 or 200 to 86400000");
  if (vm.count("frames")) {
    const long long n = vm["frames"].as<long long>();
    if (n < 1 || n > 100'000'000) throw UsageError("--frames must be between 1 and 100000000");
    p.stop_frame = static_cast<std::uint32_t>(n);
  }
  if (vm.count("json")) p.json = vm["json"].as<std::string>();
  p.quiet = vm.count("quiet") > 0;
  if (vm.count("publish")) {
    RedisTarget to;
    try {
      to = parseRedisUrl(vm["publish"].as<std::string>());
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--publish: ") + e.what());
    }
    if (to.url() == source.url())
      throw UsageError("--publish " + to.url() + " is the stream being watched: publish to another one");
  }
  const Model model = loadModelFrom(vm);
  blockStopSignals();  // before the publisher's thread starts, so it inherits the mask
  // Declared before the session, which feeds it, so it outlives it.
  const std::unique_ptr<StreamOutputs> outputs = streamOutputsFrom(vm, model, "kumite spectate", p.quiet, !p.headless);
  p.config.copy = outputs.get();
  if (p.headless) return ModeEnd(runHeadless(model, p, outputs.get()));
#if KUMITE_HAS_CLIENT
  const auto w = watchInWindow<RedisSpectatorSession>(p.window_args, model, p.config, p.stop_frame, outputs.get(), "the stream");
  if (!w.session) return w.end;
  const RedisSpectatorSummary s = w.session->summary();
  if (s.started) std::cout << summaryText(s, p.config.url);
  if (!p.json.empty() && s.started) writeJson(p.json, summaryJson(s, w.session->current(), model, p.config.url));
  ModeEnd end = w.end;
  if (end.code == 0) end.code = !s.started ? 5 : s.complete || w.stopped || s.end == "quit" ? 0 : 6;
  return end;
#else
  throw UsageError("this build has no window: use --headless");
#endif
}

}  // namespace kumite::app
