#include <cstdio>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <thread>

#include "../../src/app/cli.h"
#include "bench_common.h"
#include "bench_control.h"
#include "kumite/control/planner.h"
#include "kumite/game/local_session.h"

namespace po = boost::program_options;

namespace kumite::bench {
namespace {}  // namespace

double PlannerTiming::meanMs() const {
  return ms.empty() ? 0 : std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size());
}

// Plans `frames` frames of a right-hand head punch against a passive guard, restarting the
// task whenever it ends, and times every planning frame.
PlannerTiming timePlanner(const Model& m, int threads, int frames) {
  ThreadPool pool(threads);
  Planner p(m, 0, pool, 17);
  World w(m);
  w.load(initialState(m, 0.75));
  FighterTasks tasks{};
  PlannerTiming t;
  t.threads = threads;
  double rollouts = 0, physics = 0, total = 0;
  for (int f = 0; f < frames; ++f) {
    if (f % 15 == 0)
      tasks[static_cast<std::size_t>((f / 15) % 2)] = Task::punch(f % 30 ? HitTarget::Chest : HitTarget::Head, w.frame());
    const PlanResult r = p.plan(w.save(), tasks, 0.0, {}, PlanBudget{m.paper.n_cmaes_updates, 0});
    w.step(r.action, Action::guard(m));
    if (w.result() != MatchResult::Running) w.load(initialState(m, 0.75));
    t.ms.push_back(r.ms);
    t.generations += r.generations;
    rollouts += r.rollouts;
    physics += r.physics_ms;
    total += r.ms;
  }
  t.generations /= frames;
  t.rollouts_per_s = rollouts / (total / 1000.0);
  t.physics_share = physics / (total * threads);
  return t;
}

std::vector<double> timeLocalMatch(const Model& m, int threads, Schedule schedule, int frames, double* cpu_ms) {
  LocalSessionConfig c;
  c.player_is_ai = true;
  c.ai_level = 3;
  c.seed = 29;
  c.threads = threads;
  c.side_by_side = schedule != Schedule::OneAfterTheOther;
  c.share_workers = schedule == Schedule::SideBySideShared;
  c.wall_clock_cap = false;
  LocalSession session(m, c);
  std::vector<double> ms;
  const std::clock_t cpu0 = std::clock();
  for (int f = 0; f < frames; ++f) {
    const double t0 = nowSeconds();
    if (!session.stepBlocking() && session.current().result != MatchResult::Running) break;
    ms.push_back(1000 * (nowSeconds() - t0));
  }
  if (cpu_ms)
    *cpu_ms =
        ms.empty() ? 0 : 1000.0 * static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC / static_cast<double>(ms.size());
  return ms;
}

int runPlannerBench(const std::vector<std::string>& args) {
  po::options_description opts("kumite-bench planner: planning cost at the paper's budget");
  opts.add_options()("help,h", "show this help")("frames", po::value<int>()->default_value(60)->value_name("N"),
                                                 "planning frames to time per thread count")(
      "repeat", po::value<int>()->default_value(3)->value_name("R"),
      "runs per thread count; the fastest is reported (the work is identical, the machine is not)")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the numbers as JSON");
  addRolloutsOption(opts);
  app::addDataOption(opts);
  const auto vm = app::parseArgs(args, opts);
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  const int frames = vm["frames"].as<int>();
  if (frames < 5 || frames > 100000) throw app::UsageError("--frames must be between 5 and 100000");
  const int repeat = vm["repeat"].as<int>();
  if (repeat < 1 || repeat > 100) throw app::UsageError("--repeat must be between 1 and 100");
  const Model m = loadModelWithRollouts(vm);
  const int horizon = static_cast<int>(std::lround(m.planner.rollout_horizon / m.paper.dt));
  std::printf(
      "planner: rollouts '%s' (%d substeps, %d solver iterations, opponent %s, collisions %s), fighter 0 punching a passive "
      "guard at 0.75 m,\n"
      "  %d generations x %d candidates x %d-frame rollouts (%.2f s of the plan's %.2f s)\n",
      m.planner.rollouts.c_str(), m.planner.rollout_substeps, m.planner.rollout_solver_iterations,
      m.planner.rollout_opponent_track ? "track" : "simulate", m.planner.rollout_needed_pairs ? "needed" : "all",
      m.paper.n_cmaes_updates, m.planner.rollout_population, horizon, horizon * m.paper.dt, m.paper.tau_horizon);
  std::printf("  machine at the start: %s\n", loadNote().c_str());
  const double frame_ms = 1000.0 * m.paper.dt;
  nlohmann::ordered_json json = {{"rollouts", m.planner.rollouts},
                                 {"frames", frames},
                                 {"generations_budget", m.paper.n_cmaes_updates},
                                 {"population", m.planner.rollout_population},
                                 {"horizon_frames", horizon},
                                 {"repeat", repeat},
                                 {"runs", nlohmann::ordered_json::array()},
                                 {"local_match", nlohmann::ordered_json::array()}};
  app::Progress progress("runs", static_cast<std::uint64_t>(5 * repeat), app::stderrIsTerminal());
  std::vector<PlannerTiming> runs;
  std::vector<std::pair<double, double>> spread;  // slowest and fastest mean per thread count
  std::uint64_t done = 0;
  for (int threads : {1, 2}) {
    PlannerTiming best;
    double best_mean = 0, worst_mean = 0;
    for (int r = 0; r < repeat; ++r) {
      PlannerTiming t = timePlanner(m, threads, frames);
      const double mean = t.meanMs();
      if (r == 0 || mean < best_mean) {
        best = std::move(t);
        best_mean = mean;
      }
      worst_mean = std::max(worst_mean, mean);
      progress.update(++done);
    }
    runs.push_back(std::move(best));
    spread.emplace_back(worst_mean, best_mean);
  }
  // The two planners of a local match, as LocalSession schedules them, on 2 threads.
  constexpr std::array<Schedule, 3> kSchedules{Schedule::OneAfterTheOther, Schedule::SideBySideSplit, Schedule::SideBySideShared};
  std::array<std::vector<double>, 3> match;  // per schedule: the fastest run's frames
  std::array<double, 3> match_mean{}, match_worst{}, match_cpu{};
  for (std::size_t side = 0; side < kSchedules.size(); ++side)
    for (int r = 0; r < repeat; ++r) {
      double cpu = 0;
      std::vector<double> ms = timeLocalMatch(m, 2, kSchedules[side], frames, &cpu);
      if (r == 0 || cpu < match_cpu[side]) match_cpu[side] = cpu;
      const double mean = ms.empty() ? 0 : std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size());
      if (r == 0 || mean < match_mean[side]) {
        match[side] = std::move(ms);
        match_mean[side] = mean;
      }
      match_worst[side] = std::max(match_worst[side], mean);
      progress.update(++done);
    }
  progress.finish();
  std::printf("  fastest of %d runs per thread count\n", repeat);
  std::printf("one planner:\n%8s %12s %12s %12s %12s %14s %10s %16s\n", "threads", "ms/frame", "frame used", "p95 ms",
              "gens/frame", "rollouts/s", "physics", "1 planner speed");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const PlannerTiming& t = runs[i];
    const double mean = t.meanMs();
    const double p95 = quantile(t.ms, 0.95);
    // The fastest game speed at which the planner keeps up: one frame of game time must
    // not take less wall time than planning it.
    const double one = std::min(1.0, frame_ms / mean);
    // Frame used: planning time over one frame of real time (below 100%: headroom at 1.0x).
    std::printf("%8d %12.1f %11.0f%% %12.1f %12.1f %14.0f %9.0f%% %15.2fx   (slowest run %.1f ms)\n", t.threads, mean,
                100 * mean / frame_ms, p95, t.generations, t.rollouts_per_s, 100 * t.physics_share, one, spread[i].first);
    json["runs"].push_back({{"threads", t.threads},
                            {"ms_per_frame", mean},
                            {"p95_ms", p95},
                            {"frame_used", mean / frame_ms},
                            {"generations_per_frame", t.generations},
                            {"rollouts_per_s", t.rollouts_per_s},
                            {"physics_share", t.physics_share},
                            {"speed_one_planner", one},
                            {"slowest_run_ms_per_frame", spread[i].first}});
  }
  std::printf(
      "two planners of a local match (AI level 3 against level 3, %d frames, 2 threads, generations counted):\n%22s %12s %12s "
      "%12s %16s %12s\n",
      frames, "schedule", "ms/frame", "frame used", "p95 ms", "2 planners speed", "CPU ms/frame");
  for (std::size_t side = 0; side < kSchedules.size(); ++side) {
    const double mean = match_mean[side], p95 = quantile(match[side], 0.95);
    const double speed = mean > 0 ? std::min(1.0, frame_ms / mean) : 0;
    const char* name = side == 0 ? "one after the other" : side == 1 ? "side by side, split" : "side by side, shared";
    std::printf("%22s %12.1f %11.0f%% %12.1f %15.2fx %12.1f   (slowest run %.1f ms)\n", name, mean, 100 * mean / frame_ms, p95,
                speed, match_cpu[side], match_worst[side]);
    json["local_match"].push_back({{"schedule", name},
                                   {"ms_per_frame", mean},
                                   {"p95_ms", p95},
                                   {"frame_used", mean / frame_ms},
                                   {"speed_two_planners", speed},
                                   {"slowest_run_ms_per_frame", match_worst[side]},
                                   {"cpu_ms_per_frame", match_cpu[side]}});
  }
  const double two = match_mean[2] > 0 ? std::min(1.0, frame_ms / match_mean[2]) : 0;
  std::printf(
      "  speed_two_planners = %.2fx (side by side sharing the workers, as a local match runs them; 1.00x: both planners "
      "within one real-time frame)\n"
      "  split: each planner on its own thread; shared: both planners' rollouts on both threads, the one whose generation "
      "ends first helping the other;\n"
      "  CPU ms/frame: the whole process's CPU time per frame (least of the runs), both planners on all threads: on 2 idle "
      "cores no schedule's\n"
      "  ms/frame can be below half of it, and unlike ms/frame it hardly depends on the machine's load\n",
      two);
  std::printf("  real time allows %.1f ms per frame; the share of planning time inside World::step shows what limits it\n",
              frame_ms);
  std::printf("  machine at the end: %s\n", loadNote().c_str());
  json["speed_two_planners"] = two;
  if (vm.count("json")) app::writeJson(vm["json"].as<std::string>(), json);
  return 0;
}

}  // namespace kumite::bench
