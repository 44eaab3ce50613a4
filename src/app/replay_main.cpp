// `kumite replay FILE`: the record is read and indexed here; the window (client/replay_window)
// or the re-simulation (game/replay_verify) takes it from there.

#include "replay_main.h"

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include "cli.h"
#include "game/record_file.h"
#include "game/redis_reader.h"
#include "game/replay_timeline.h"
#include "game/replay_verify.h"
#include "kumite/game/replay_session.h"
#include "kumite/sim/hash.h"
#if KUMITE_HAS_CLIENT
#include "client/replay_window.h"
#endif

namespace po = boost::program_options;

namespace kumite::app {
namespace {

// Exit code of a re-simulation that disagrees with the record.
constexpr int kDisagrees = 7;

// The window's own options (client_options.cpp), handed to the window; true for those that
// take a value.
const std::map<std::string, bool>& windowOptions() {
  static const std::map<std::string, bool> options = {{"--size", true},   {"--palette", true},    {"--script", true},
                                                      {"--frames", true}, {"--screenshot", true}, {"--swap-buttons", false},
                                                      {"--mute", false},  {"--no-hud", false},    {"--script-start", true}};
  return options;
}

// Reads a whole match stream from Redis, from its header to its End (waiting while the match
// is still being played); gives up after `timeout_ms` without anything new.
Record readRedisStream(const Model& model, const std::string& url, int timeout_ms, bool show) {
  RedisTarget target;
  try {
    target = parseRedisUrl(url);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  RedisReaderOptions o;
  o.from_start = true;
  o.log = [show](const std::string& line) {
    if (show) std::fprintf(stderr, "kumite replay: redis: %s\n", line.c_str());
  };
  RedisReader reader(target, o);
  Record r;
  r.model_hash = model.hash();
  auto last = std::chrono::steady_clock::now();
  for (;;) {
    // The state before the entries: "ended" then means the End is among them.
    const RedisReaderStatus st = reader.status();
    std::vector<StreamEntry> got = reader.poll();
    if (!got.empty()) last = std::chrono::steady_clock::now();
    for (StreamEntry& e : got) r.entries.push_back(std::move(e));
    if (st.state == RedisReadState::Failed) throw RecordError(target.url() + ": " + st.last_error);
    if (st.state == RedisReadState::Ended) break;
    if (std::chrono::steady_clock::now() - last > std::chrono::milliseconds(timeout_ms)) {
      if (r.entries.empty())
        throw RecordError(target.url() + ": nothing read for " + std::to_string(timeout_ms / 1000) + " s (" +
                          redisReadStateName(st.state) + (st.last_error.empty() ? "" : ": " + st.last_error) + ")");
      std::fprintf(stderr, "kumite replay: %s: nothing new for %d s: checking the %zu entries read (no end yet)\n",
                   target.url().c_str(), timeout_ms / 1000, r.entries.size());
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (show) std::fprintf(stderr, "kumite replay: read %zu entries from %s\n", r.entries.size(), target.url().c_str());
  return r;
}

int verify(const Model& model, const Record& record, const po::variables_map& vm) {
  const bool show = !vm.count("quiet") && (vm.count("progress") || stderrIsTerminal());
  std::unique_ptr<Progress> bar;
  const VerifyReport rep = verifyRecord(model, record, [&](std::uint32_t done, std::uint32_t total) {
    if (!show) return;
    if (!bar) bar = std::make_unique<Progress>("re-simulated frames", std::max<std::uint32_t>(1, total), true);
    bar->update(done);
  });
  if (bar) bar->finish();
  std::cout << verifyText(rep, model);
  if (vm.count("json")) writeJson(vm["json"].as<std::string>(), verifyJson(rep, model));
  const MatchState& s = rep.final_state;
  std::printf("frame=%u hash=%s score=%d:%d\n", s.frame, hashHex(s.hash(model)).c_str(), s.fighters[0].score,
              s.fighters[1].score);
  std::fflush(stdout);
  if (!rep.error.empty()) return 1;
  return rep.ok() ? 0 : kDisagrees;
}

}  // namespace

int runReplay(const std::vector<std::string>& args) {
  po::options_description opts("kumite replay FILE: play back a match record");
  opts.add_options()("help,h", "show this help")(
      "headless", "no window: re-simulate every frame, check every recorded hash, say where it first disagrees")(
      "json", po::value<std::string>()->value_name("FILE"), "--headless: also write the report as JSON to FILE")(
      "progress", "--headless: show progress on stderr even when it is not a terminal")(
      "quiet", "--headless: no progress output")("speed", po::value<double>()->default_value(1.0, "1.0")->value_name("X"),
                                                 "window: playback speed, 0.12 to 4")(
      "start", po::value<long long>()->value_name("FRAME"), "window: start at this frame (default: the first)")(
      "paused", "window: start paused")("timeout-ms", po::value<int>()->default_value(10000)->value_name("MS"),
                                        "a redis:// stream: give up waiting for more after MS ms with nothing new")(
      "side", po::value<int>()->value_name("F"),
      "window: show the match from fighter F's side, 0 (host) or 1 (default: the recorder's)");
  addDataOption(opts);
  po::options_description all = opts;
  all.add_options()("file", po::value<std::string>(), "the record, or redis://HOST[:PORT]/MATCH");
  po::positional_options_description pos;
  pos.add("file", 1);

  std::vector<std::string> own, window;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const auto it = windowOptions().find(args[i].substr(0, args[i].find('=')));
    if (it == windowOptions().end()) {
      own.push_back(args[i]);
      continue;
    }
    window.push_back(args[i]);
    if (it->second && args[i].find('=') == std::string::npos && i + 1 < args.size()) window.push_back(args[++i]);
  }
  const auto vm = parseArgs(own, all, &pos);
  if (vm.count("help")) {
    std::cout << "usage: kumite replay FILE [options]            play a match record in a window\n"
                 "       kumite replay FILE --headless [options] re-simulate it and check every recorded hash\n"
                 "       kumite replay redis://HOST[:PORT]/MATCH --headless [options]\n"
                 "                                               the same for a match stream in Redis (read to its end)\n\n"
              << opts
              << "\nIn a window the window's own options also apply (--size, --palette, --script, --frames, --screenshot,\n"
                 "--swap-buttons, --mute, --no-hud). Keys: Space pause, Left/Right -/+5 s, ',' '.' one frame, Home/End,\n"
                 "+/- and 1-8 speed (0.12x to 4x), click or drag the timeline bar to seek, Tab the other side,\n"
                 "W/S move the camera (F: follow again), A/D orbit, Up/Down tilt, wheel zoom, Q quit (when paused).\n"
                 "--headless ends with the line: frame=<N> hash=<16 hex digits> score=<a>:<b>\n"
                 "exit codes: 0 done (headless: every hash agrees), 1 the record cannot be read, 2 bad command line,\n"
                 "            3 bad data, 4 no display, 7 the re-simulation disagrees with the record\n";
    return 0;
  }
  if (!vm.count("file")) throw UsageError("kumite replay needs a record: kumite replay FILE");
  const bool headless = vm.count("headless") > 0;
  if (headless && !window.empty()) throw UsageError(window.front() + " is a window option; --headless has no window");
  if (!headless && vm.count("json")) throw UsageError("--json is for --headless");
  ReplaySessionConfig config;
  config.speed = vm["speed"].as<double>();
  if (!(config.speed >= ReplaySession::kMinSpeed - 1e-9 && config.speed <= ReplaySession::kMaxSpeed + 1e-9))
    throw UsageError("--speed must be between 0.12 and 4");
  config.paused = vm.count("paused") > 0;
  if (vm.count("start")) {
    config.start_frame = vm["start"].as<long long>();
    if (config.start_frame < 0) throw UsageError("--start must be a frame, 0 or more");
  }
  if (vm.count("side")) {
    config.viewpoint = vm["side"].as<int>();
    if (config.viewpoint != 0 && config.viewpoint != 1) throw UsageError("--side must be 0 or 1");
  }
  const Model model = loadModelFrom(vm);
  const std::string file = vm["file"].as<std::string>();
  if (isRedisUrl(file)) {
    if (!headless) throw UsageError("a Redis stream is re-simulated with --headless; to watch it: kumite spectate " + file);
    const int timeout_ms = vm["timeout-ms"].as<int>();
    if (timeout_ms < 200 || timeout_ms > 86'400'000) throw UsageError("--timeout-ms must be 200 to 86400000");
    return verify(model, readRedisStream(model, file, timeout_ms, !vm.count("quiet")), vm);
  }
  const auto record = std::make_shared<const Record>(loadRecord(file));
  if (headless) return verify(model, *record, vm);
#if KUMITE_HAS_CLIENT
  std::shared_ptr<const ReplayTimeline> timeline;
  try {
    timeline = std::make_shared<const ReplayTimeline>(model, record);
  } catch (const RecordError& e) {
    throw RecordError(file + ": " + e.what());
  }
  return client::runReplayWindow(window, model, timeline, config);
#else
  throw UsageError("this build has no window: use kumite replay FILE --headless");
#endif
}

}  // namespace kumite::app
