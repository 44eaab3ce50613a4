// kumite-bench tradeoff: every [rollouts NAME] configuration of params.kv, speed and quality
// side by side, each as a ratio to the reference configuration (by default "baseline", the
// planner at the paper's budget, as it was before issue 13).
// Speed: one planner's ms per frame on 2 threads (kumite-bench planner's scenario) and the two
// planners of a local match as LocalSession runs them (side by side), as a share of a
// real-time frame and the game speed that allows. Quality: kumite-bench quality's trials
// (Move error, punch hit rates against the passive guard and the blocking AI, median frames to
// the hit), counted in generations, so they do not depend on the machine's load. A blocking
// trial has two planners, so each configuration plays it both ways against the reference: its
// punches against the reference's blocking AI, and the reference's punches against its own.

#include <algorithm>
#include <cstdio>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "../../src/app/cli.h"
#include "bench_common.h"
#include "bench_control.h"

namespace po = boost::program_options;

namespace kumite::bench {

void addRolloutsOption(po::options_description& opts) {
  opts.add_options()("rollouts", po::value<std::string>()->value_name("NAME"),
                     "use the [rollouts NAME] configuration of params.kv instead of [planner] rollouts");
}

Model loadModelWithRollouts(const po::variables_map& vm) {
  Model m = app::loadModelFrom(vm);
  if (!vm.count("rollouts")) return m;
  const std::string name = vm["rollouts"].as<std::string>();
  for (const RolloutConfig& c : m.rollout_configs)
    if (c.name == name) return m.withRollouts(name);
  std::string known;
  for (const RolloutConfig& c : m.rollout_configs) known += (known.empty() ? "" : ", ") + c.name;
  throw app::UsageError("--rollouts: params.kv has no [rollouts " + name + "] (it has: " + known + ")");
}

namespace {

struct Row {
  std::string name;
  double one_ms = 0, two_ms = 0;  // one planner, 2 threads; the local match's two planners side by side
  QualitySummary q;
};

double fastestMean(int repeat, const std::function<std::vector<double>()>& run) {
  double best = 0;
  for (int r = 0; r < repeat; ++r) {
    const std::vector<double> ms = run();
    const double mean = ms.empty() ? 0 : std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size());
    if (r == 0 || mean < best) best = mean;
  }
  return best;
}

double ratio(double v, double ref) { return ref != 0 ? v / ref : 0; }

}  // namespace

int runTradeoffBench(const std::vector<std::string>& args) {
  po::options_description opts(
      "kumite-bench tradeoff: speed and quality of every [rollouts] configuration, as ratios to the reference");
  opts.add_options()("help,h", "show this help")("trials", po::value<int>()->default_value(50)->value_name("N"),
                                                 "quality trials per task")(
      "frames", po::value<int>()->default_value(60)->value_name("N"), "planning frames to time")(
      "repeat", po::value<int>()->default_value(3)->value_name("R"), "timing runs; the fastest is reported")(
      "reference", po::value<std::string>()->default_value("baseline")->value_name("NAME"),
      "the configuration the ratios compare with (default: baseline, the planner at the paper's budget)")(
      "only", po::value<std::string>()->value_name("NAMES"), "comma-separated configurations to run (default: all)")(
      "no-timing", "skip the timings (quality only: on a loaded machine the timings mean little)")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the table as JSON");
  app::addDataOption(opts);
  const auto vm = app::parseArgs(args, opts);
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  const int trials = vm["trials"].as<int>(), frames = vm["frames"].as<int>(), repeat = vm["repeat"].as<int>();
  if (trials < 1 || trials > 100000) throw app::UsageError("--trials must be between 1 and 100000");
  if (frames < 5 || frames > 100000) throw app::UsageError("--frames must be between 5 and 100000");
  if (repeat < 1 || repeat > 100) throw app::UsageError("--repeat must be between 1 and 100");
  const bool timing = !vm.count("no-timing");
  const Model base = app::loadModelFrom(vm);
  const std::string reference = vm["reference"].as<std::string>();
  std::vector<std::string> names;
  if (vm.count("only")) {
    std::stringstream in(vm["only"].as<std::string>());
    for (std::string n; std::getline(in, n, ',');) names.push_back(n);
  } else {
    for (const RolloutConfig& c : base.rollout_configs) names.push_back(c.name);
  }
  if (std::find(names.begin(), names.end(), reference) == names.end()) names.insert(names.begin(), reference);
  for (const std::string& n : names) {
    bool known = false;
    for (const RolloutConfig& c : base.rollout_configs) known |= c.name == n;
    if (!known) throw app::UsageError("no [rollouts " + n + "] configuration in params.kv");
  }
  const double frame_ms = 1000.0 * base.paper.dt;
  std::printf("tradeoff: %zu rollout configurations, %d quality trials per task%s; ratios to '%s'\n", names.size(), trials,
              timing ? "" : ", no timings", reference.c_str());
  if (timing) std::printf("  machine: %s\n", loadNote().c_str());
  const Model ref_model = base.withRollouts(reference);
  std::vector<Row> rows;
  for (const std::string& n : names) {
    const Model m = base.withRollouts(n);
    Row r;
    r.name = n;
    std::fprintf(stderr, "tradeoff: %s\n", n.c_str());
    if (timing) {
      r.one_ms = fastestMean(repeat, [&] { return timePlanner(m, 2, frames).ms; });
      r.two_ms = fastestMean(repeat, [&] { return timeLocalMatch(m, 2, Schedule::SideBySideShared, frames); });
    }
    ThreadPool pool(2);
    r.q = measureQuality(m, ref_model, pool, trials);
    rows.push_back(r);
  }
  const Row& ref = *std::find_if(rows.begin(), rows.end(), [&](const Row& r) { return r.name == reference; });
  auto speed = [&](double ms) { return ms > 0 ? std::min(1.0, frame_ms / ms) : 0.0; };
  // Without timings the speed columns print "-", not zeros.
  auto cell = [&](const char* fmt, double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, fmt, v);
    return std::string(timing ? buf : "-");
  };
  std::printf("%-12s %20s %29s %20s %17s %17s %9s\n", "", "one planner, 2 thr.", "two planners side by side", "Move error",
              "punch hit rate", "frames to hit", "blocks");
  std::printf("%-12s %9s %10s %9s %10s %8s %9s %10s %8s %8s %8s %8s %9s\n", "rollouts", "ms", "frame", "ms", "frame", "speed",
              "p50", "p90", "passive", "blocking", "passive", "blocking", "let thr.");
  nlohmann::ordered_json json = {{"trials", trials},
                                 {"frames", frames},
                                 {"repeat", repeat},
                                 {"reference", reference},
                                 {"game", base.planner.rollouts},
                                 {"configurations", nlohmann::ordered_json::array()}};
  for (const Row& r : rows) {
    const QualitySummary& q = r.q;
    const std::string name = r.name + (r.name == base.planner.rollouts ? " *" : "");
    std::printf("%-12s %9s %10s %9s %10s %8s %6.2f cm %7.2f cm %7.0f%% %7.0f%% %8.0f %8.0f %8.0f%%\n", name.c_str(),
                cell("%.1f", r.one_ms).c_str(), cell("%.0f%%", 100 * r.one_ms / frame_ms).c_str(),
                cell("%.1f", r.two_ms).c_str(), cell("%.0f%%", 100 * r.two_ms / frame_ms).c_str(),
                cell("%.2fx", speed(r.two_ms)).c_str(), q.move_median_cm, q.move_p90_cm, 100 * q.passive_rate,
                100 * q.blocking_rate, q.passive_frames, q.blocking_frames, 100 * q.let_through_rate);
    std::printf("%-12s %9s %10s %9s %10s %8s %8.2fx %9.2fx %7.2fx %7.2fx %7.2fx %7.2fx %8.2fx\n", "  ratio",
                cell("%.2fx", ratio(r.one_ms, ref.one_ms)).c_str(), "", cell("%.2fx", ratio(r.two_ms, ref.two_ms)).c_str(),
                "", cell("%.2fx", ratio(speed(r.two_ms), speed(ref.two_ms))).c_str(),
                ratio(q.move_median_cm, ref.q.move_median_cm), ratio(q.move_p90_cm, ref.q.move_p90_cm),
                ratio(q.passive_rate, ref.q.passive_rate), ratio(q.blocking_rate, ref.q.blocking_rate),
                ratio(q.passive_frames, ref.q.passive_frames), ratio(q.blocking_frames, ref.q.blocking_frames),
                ratio(q.let_through_rate, ref.q.let_through_rate));
    json["configurations"].push_back({{"rollouts", r.name},
                                      {"one_planner_ms", r.one_ms},
                                      {"one_planner_frame_share", r.one_ms / frame_ms},
                                      {"two_planners_ms", r.two_ms},
                                      {"two_planners_frame_share", r.two_ms / frame_ms},
                                      {"speed_two_planners", speed(r.two_ms)},
                                      {"move_median_cm", q.move_median_cm},
                                      {"move_p90_cm", q.move_p90_cm},
                                      {"passive_hit_rate", q.passive_rate},
                                      {"blocking_hit_rate", q.blocking_rate},
                                      {"passive_median_frames", q.passive_frames},
                                      {"blocking_median_frames", q.blocking_frames},
                                      {"let_through_rate", q.let_through_rate},
                                      {"one_planner_ms_ratio", ratio(r.one_ms, ref.one_ms)},
                                      {"two_planners_ms_ratio", ratio(r.two_ms, ref.two_ms)},
                                      {"move_median_ratio", ratio(q.move_median_cm, ref.q.move_median_cm)},
                                      {"move_p90_ratio", ratio(q.move_p90_cm, ref.q.move_p90_cm)},
                                      {"passive_hit_rate_ratio", ratio(q.passive_rate, ref.q.passive_rate)},
                                      {"blocking_hit_rate_ratio", ratio(q.blocking_rate, ref.q.blocking_rate)},
                                      {"passive_frames_ratio", ratio(q.passive_frames, ref.q.passive_frames)},
                                      {"blocking_frames_ratio", ratio(q.blocking_frames, ref.q.blocking_frames)},
                                      {"let_through_rate_ratio", ratio(q.let_through_rate, ref.q.let_through_rate)}});
  }
  std::printf(
      "  * the game's choice ([planner] rollouts). One planner: ms per frame on 2 threads and its share of a %.1f ms real-time "
      "frame;\n"
      "  two planners: a local match (AI level 3 against level 3) side by side on 2 threads, fastest of %d runs of %d frames, "
      "and the game\n"
      "  speed that allows (speed_two_planners). Quality: kumite-bench quality's set-ups, %d trials each; Move error at task "
      "end;\n"
      "  'blocking': these punches against the blocking AI on the reference's rollouts (higher: it punches better); 'let "
      "thr.': the\n"
      "  reference's punches scoring against this configuration's blocking AI (lower: it blocks better). Timings depend on "
      "the\n"
      "  machine's load; quality does not.\n",
      frame_ms, repeat, frames, trials);
  if (vm.count("json")) app::writeJson(vm["json"].as<std::string>(), json);
  return 0;
}

}  // namespace kumite::bench
