#include "bench_replay.h"

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>

#include "../../src/app/cli.h"
#include "bench_common.h"
#include "game/match_recorder.h"
#include "game/replay_timeline.h"
#include "kumite/game/replay_session.h"
#include "kumite/sim/scenario.h"

namespace po = boost::program_options;

namespace kumite::bench {
namespace {

// A scripted match played until one fighter has points_to_win (or `max_frames`), recorded
// as the window records: keyframes every 3 s.
Record hundredPointMatch(const Model& model, std::uint32_t max_frames) {
  MatchRecorder rec(model, {});
  World w(model);
  w.load(initialState(model, 0.8));
  rec.started(w.save(), 1.0, false);
  while (w.result() == MatchResult::Running && w.frame() < max_frames) {
    const std::uint32_t f = w.frame();
    const std::array<Action, 2> a{scenarioAction(model, Scenario::Sparring, 11, 0, f),
                                  scenarioAction(model, Scenario::Sparring, 11, 1, f)};
    w.step(a[0], a[1]);
    rec.stepped(a, {}, w.save());
  }
  rec.finish(RecordEnd::MatchOver, true, "bench");
  return rec.record();
}

struct Timing {
  double mean = 0, p50 = 0, p95 = 0, max = 0;
};

Timing timeSeeks(const Model& model, const std::shared_ptr<const Record>& record, int seeks, std::uint64_t seed,
                 bool to_keyframes = false) {
  const auto timeline = std::make_shared<const ReplayTimeline>(model, record);
  ReplaySession session(model, timeline);
  std::mt19937_64 rng(seed);
  std::vector<double> ms;
  for (int i = 0; i < seeks; ++i) {
    auto frame = static_cast<std::int64_t>(timeline->firstFrame() + rng() % (timeline->lastFrame() - timeline->firstFrame() + 1));
    if (to_keyframes) frame = timeline->keyframeFor(static_cast<std::uint32_t>(frame)).frame;
    session.seek(frame);
    ms.push_back(session.lastSeekMs());
  }
  Timing t;
  for (double v : ms) t.mean += v / double(ms.size());
  t.p50 = quantile(ms, 0.5);
  t.p95 = quantile(ms, 0.95);
  t.max = quantile(ms, 1.0);
  return t;
}

}  // namespace

int runSeekBench(const std::vector<std::string>& args) {
  po::options_description opts("kumite-bench seek: replay seek time, anywhere in a 100-point match");
  opts.add_options()("help,h", "show this help")("record", po::value<std::string>()->value_name("FILE"),
                                                 "time this record (default: a 100-point scripted match made here)")(
      "seeks", po::value<int>()->default_value(200)->value_name("N"), "seeks to random frames")(
      "seed", po::value<unsigned long long>()->default_value(1)->value_name("S"), "seed of the frames chosen")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the numbers as JSON");
  app::addDataOption(opts);
  const auto vm = app::parseArgs(args, opts);
  if (vm.count("help")) {
    std::cout << opts << "\nTarget: every seek under 200 ms.\n";
    return 0;
  }
  const int seeks = vm["seeks"].as<int>();
  if (seeks < 1 || seeks > 100000) throw app::UsageError("--seeks must be 1 to 100000");
  const Model model = app::loadModelFrom(vm);
  std::shared_ptr<const Record> record;
  if (vm.count("record")) {
    record = std::make_shared<const Record>(loadRecord(vm["record"].as<std::string>()));
  } else {
    std::fprintf(stderr, "seek: recording a 100-point scripted match...\n");
    record = std::make_shared<const Record>(hundredPointMatch(model, 60 * 60 * 30));
  }
  // The same frames without the keyframes: every seek steps from the first frame.
  auto bare = std::make_shared<Record>(*record);
  bool first = true;
  std::erase_if(bare->entries, [&](const StreamEntry& e) {
    if (!std::holds_alternative<StreamSnapshot>(e)) return false;
    return !std::exchange(first, false);
  });
  const ReplayTimeline timeline(model, record);
  const auto& end = timeline.end();
  const std::uint32_t frames = timeline.lastFrame() - timeline.firstFrame();
  const Timing with = timeSeeks(model, record, seeks, vm["seed"].as<unsigned long long>());
  const Timing keyframes = timeSeeks(model, record, seeks, vm["seed"].as<unsigned long long>(), true);
  const Timing without = timeSeeks(model, bare, std::max(1, seeks / 10), vm["seed"].as<unsigned long long>());
  std::printf("seek: record of %u frames (%.0f s of game time), %zu keyframes, score %d:%d\n", frames, frames * model.paper.dt,
              timeline.keyframes().size(), end ? end->score[0] : 0, end ? end->score[1] : 0);
  std::printf("seek: with keyframes    %d seeks: mean %.2f ms, median %.2f, p95 %.2f, max %.2f ms (target < 200 ms: %s)\n", seeks,
              with.mean, with.p50, with.p95, with.max, with.max < 200 ? "met" : "MISSED");
  std::printf("seek: onto keyframes    %d seeks: mean %.2f ms, max %.2f ms (the fixed part: a new World, the snapshot loaded)\n",
              seeks, keyframes.mean, keyframes.max);
  std::printf("seek: from the start    %d seeks: mean %.2f ms, max %.2f ms; keyframes make seeks %.0fx faster\n",
              std::max(1, seeks / 10), without.mean, without.max, with.mean > 0 ? without.mean / with.mean : 0);
  if (vm.count("json"))
    app::writeJson(vm["json"].as<std::string>(),
                   nlohmann::ordered_json{{"frames", frames},
                                          {"keyframes", timeline.keyframes().size()},
                                          {"seeks", seeks},
                                          {"ms", {{"mean", with.mean}, {"p50", with.p50}, {"p95", with.p95}, {"max", with.max}}},
                                          {"keyframe_ms", {{"mean", keyframes.mean}, {"max", keyframes.max}}},
                                          {"from_start_ms", {{"mean", without.mean}, {"max", without.max}}},
                                          {"target_met", with.max < 200}});
  return 0;
}

}  // namespace kumite::bench
