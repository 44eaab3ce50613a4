// kumite-bench quality: seeded trials of the paper's tasks. Set-ups (fixed, documented):
// - Move: fighters 1.0 m apart, opponent holding its guard; the target is the hand's guard
//   position plus an offset drawn uniformly from x ∈ [0.05, 0.20] (forward), y ∈ [−0.10,
//   0.10], z ∈ [−0.12, 0.10] m in the fighter frame; alternate hands. Error at task end =
//   distance after τ_MaxTask (15 frames); time = first frame within σ_Move.
// - Punch, passive: fighters 0.76 m apart (the AI's striking range, just outside the
//   distance at which the two guards touch); the opponent holds its guard by its actuators;
//   alternate hands, alternate head and chest. A trial succeeds with a scoring hit of the
//   punching hand on the asked target within τ_MaxTask (hits on the other target are
//   reported separately).
// - Punch, blocking AI: the same, the opponent commanded by the level-3 AI set to cover up
//   against every punch it sees coming (block chance 1; it reads the fist's motion on the
//   screen after its reaction time, never the punch task)
//   and to hold its cover between punches (cover chance 1), not to punch itself (its own
//   punches would take a hand out of the defence and mix counter-attacks into the measure),
//   moved by its own planner (the game's [planner] rollouts, or --blocker-rollouts NAME: the
//   puncher keeps the game's). The punch starts after 15 frames in reach, the time the AI
//   has between punches in a match to take its cover; the fighter punching holds its
//   guard (Null tasks) until then.
// - Curved punch (the paper's players' "Further suggestions"): the same two set-ups, the
//   punch carrying a drawn path (Task::path), defined in the puncher's frame (x towards the
//   opponent, y to its left, z up) as a quadratic Bezier curve from the punching hand's
//   position at the punch to the target point (control/costs.h punchPoint), bent by a
//   control point: a hook from the side, the control point kCurveBend m outwards (the
//   punching hand's side) of the segment's middle; an uppercut from below, kCurveBend m
//   under it. Trials alternate hands, then hook and uppercut, then head and chest. Measured:
//   scoring hits as above, and the fist's mean distance to the drawn path over the frames
//   from the punch to its hit (or to τ_MaxTask without one). Beside them the same trials
//   with a straight punch (no path), its fist measured against the same drawn path.

#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "../../src/app/cli.h"
#include "bench_common.h"
#include "bench_control.h"
#include "kumite/control/ai.h"
#include "kumite/control/planner.h"
#include "kumite/control/punch_path.h"
#include "kumite/sim/scenario.h"

namespace po = boost::program_options;

namespace kumite::bench {
namespace {

constexpr double kPunchDistance = 0.76;  // m between the pelvises (default of --distance)
constexpr int kCoverLead = 15;           // frames the blocking AI has before the punch

struct MoveTrial {
  double end_error = 0;
  int frames_to_sigma = -1;  // -1: never within σ_Move
};

struct PunchTrial {
  bool scored = false;
  bool blocked = false;       // the punch ended blocked (TaskLifecycle::blocked) before it scored
  double path_distance = 0;   // m: the fist's mean distance to the trial's drawn path (curved trials)
  bool other_target = false;  // scored, but on the other target
  double speed = 0;
  int points = 0;
  int frame = -1;
};

MoveTrial moveTrial(const Model& m, ThreadPool& pool, int trial) {
  Planner p(m, 0, pool, 1000 + static_cast<std::uint64_t>(trial));
  World w(m);
  w.load(initialState(m, 1.0));
  const int hand = trial % 2;
  const std::uint64_t h = mix64(0x5eedull + static_cast<std::uint64_t>(trial));
  const Eigen::Vector3d offset(0.05 + 0.15 * unitOfHash(mix64(h + 1)), -0.10 + 0.20 * unitOfHash(mix64(h + 2)),
                               -0.12 + 0.22 * unitOfHash(mix64(h + 3)));
  const Eigen::Vector3d target = w.handPosition(0, hand) + w.fighterFrame(0).linear() * offset;
  FighterTasks tasks{};
  tasks[static_cast<std::size_t>(hand)] = Task::move(target, 0);
  MoveTrial r;
  const int frames = static_cast<int>(std::lround(m.paper.tau_max_task / m.paper.dt));
  for (int f = 0; f < frames; ++f) {
    w.step(p.plan(w.save(), tasks, 0.0, {}, PlanBudget{m.paper.n_cmaes_updates, 0}).action, Action::guard(m));
    const double e = (w.handPosition(0, hand) - target).norm();
    if (r.frames_to_sigma < 0 && e <= m.paper.sigma_move) r.frames_to_sigma = f + 1;
    r.end_error = e;
  }
  return r;
}

// The drawn paths of the curved-punch trials.
enum class Curve { Hook, Uppercut };
constexpr double kCurveBend = 0.30;  // m: the Bezier control point's offset from the segment's middle
constexpr int kCurveSamples = 24;    // points of the curve before PunchPath resamples it

// Trial `trial`'s curve: hook or uppercut, alternating every two trials (hands alternate).
Curve trialCurve(int trial) { return (trial / 2) % 2 ? Curve::Uppercut : Curve::Hook; }

// The path of `curve` for fighter 0's `hand` at `target`, from where the hand is now.
PunchPath curvePath(const World& w, int hand, HitTarget target, Curve curve) {
  const Eigen::Isometry3d to_fighter = w.fighterFrame(0).inverse();
  const Eigen::Vector3d from = to_fighter * w.handPosition(0, hand), to = to_fighter * punchPoint(w, 1, target);
  const double outwards = from.y() >= 0 ? 1.0 : -1.0;  // the punching hand's side
  const Eigen::Vector3d bend =
      curve == Curve::Hook ? Eigen::Vector3d(0, outwards * kCurveBend, 0) : Eigen::Vector3d(0, 0, -kCurveBend);
  const Eigen::Vector3d control = 0.5 * (from + to) + bend;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= kCurveSamples; ++i) {
    const double t = double(i) / kCurveSamples;
    points.push_back(w.fighterFrame(0) * ((1 - t) * (1 - t) * from + 2 * (1 - t) * t * control + t * t * to));
  }
  return fighterPath(w, 0, points);
}

// One punch trial; with `curve`, the trial's drawn path is measured against, and followed
// when `follow` (else the punch is straight). The puncher starts `crouch` m ducked and holds it.
PunchTrial punchTrial(const Model& m, const Model& blocker, ThreadPool& pool, int trial, bool blocking, double distance,
                      std::optional<Curve> curve = std::nullopt, bool follow = false, double crouch = 0) {
  Planner p(m, 0, pool, 2000 + static_cast<std::uint64_t>(trial));
  Planner opp(blocker, 1, pool, 3000 + static_cast<std::uint64_t>(trial));
  AiCommander ai(blocker, 1, 3, 4000 + static_cast<std::uint64_t>(trial));
  World w(m);
  MatchState start = initialState(m, distance);
  start.fighters[0].crouch_pos = -crouch;
  w.load(start);
  const int hand = trial % 2;
  const HitTarget target = (trial / (curve ? 4 : 2)) % 2 ? HitTarget::Chest : HitTarget::Head;
  FighterTasks tasks{}, opp_tasks{};
  double opp_rail = 0;
  std::vector<Action> shared0, shared1;
  PunchTrial r;
  // Against the blocking AI the punch comes after kCoverLead frames in reach, the time the
  // AI has between punches in a match to take its cover.
  const int lead = blocking ? kCoverLead : 0;
  const int frames = lead + static_cast<int>(std::lround(m.paper.tau_max_task / m.paper.dt));
  PunchPath path;
  int measured = 0;
  for (int f = 0; f < frames && !r.scored; ++f) {
    if (f == lead) {
      if (curve) path = curvePath(w, hand, target, *curve);
      tasks[static_cast<std::size_t>(hand)] = follow ? Task::curvedPunch(target, path, static_cast<std::uint32_t>(f))
                                                     : Task::punch(target, static_cast<std::uint32_t>(f));
    }
    const MatchState s = w.save();
    // The match's rule (TaskLifecycle): a punch that was blocked is over.
    if (f > lead &&
        TaskLifecycle::blocked(tasks[static_cast<std::size_t>(hand)], s.fighters[0].hands[static_cast<std::size_t>(hand)])) {
      r.blocked = true;
      break;
    }
    Action b = Action::guard(m);
    if (blocking) {
      ai.decide(w, opp_tasks, opp_rail);  // from the screen: it sees the punch when the fist moves
      for (Task& t : opp_tasks)
        if (t.kind == TaskKind::Punch) t = Task{};  // it only defends
      opp_rail = 0;                                 // keep the distance fixed: the trial measures blocking, not footwork
      b = opp.plan(s, opp_tasks, opp_rail, shared0, PlanBudget{m.ai[2].generations, 0}).action;
      shared1 = opp.prediction(opp.opponentFrames(), opp_rail);
    }
    const Action a =
        p.plan(s, tasks, 0.0, blocking ? shared1 : std::vector<Action>{}, PlanBudget{m.paper.n_cmaes_updates, 0}).action;
    shared0 = p.prediction(p.opponentFrames(), 0.0);
    for (const Hit& h : w.step(a, b).hits) {
      if (h.fighter == 0 && h.hand == hand && h.target != target) r.other_target = true;
      if (h.fighter == 0 && h.hand == hand && h.target == target) {
        r.scored = true;
        r.speed = h.speed;
        r.points = h.points;
        r.frame = f - lead;
      }
    }
    if (curve && f >= lead) {
      r.path_distance += nearestOnPath(worldPath(w, 0, path), w.handPosition(0, hand)).distance;
      ++measured;
    }
  }
  if (measured) r.path_distance /= measured;
  return r;
}

struct PunchSummary {
  double rate = 0, median_speed = 0, median_points = 0, median_frames = 0;
  double head_rate = 0, chest_rate = 0, other_rate = 0;
  double blocked_rate = 0;  // punches that ended blocked
};

PunchSummary summarize(const std::vector<PunchTrial>& t) {
  std::vector<double> speed, points, frames;
  for (const auto& x : t)
    if (x.scored) {
      speed.push_back(x.speed);
      points.push_back(x.points);
      frames.push_back(x.frame + 1);
    }
  PunchSummary s{static_cast<double>(speed.size()) / static_cast<double>(t.size()), quantile(speed, 0.5), quantile(points, 0.5),
                 quantile(frames, 0.5)};
  int head = 0, heads = 0, chest = 0, chests = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool is_head = (i / 2) % 2 == 0;  // the trial's target, as punchTrial picks it
    (is_head ? heads : chests) += 1;
    if (t[i].scored) (is_head ? head : chest) += 1;
  }
  int other = 0;
  int blocked = 0;
  for (const auto& x : t) {
    other += !x.scored && x.other_target;
    blocked += x.blocked;
  }
  s.other_rate = double(other) / static_cast<double>(t.size());
  s.blocked_rate = double(blocked) / static_cast<double>(t.size());
  s.head_rate = heads ? double(head) / heads : 0;
  s.chest_rate = chests ? double(chest) / chests : 0;
  return s;
}

// The blocking AI's model: level 3 blocking every punch it sees and covering up, never
// waiting for a counter (the trial takes its punches away: it only defends); its planner's
// rollouts are `rollouts` (empty: the game's).
Model blockingAi(const Model& m, const std::string& rollouts = "") {
  Model blocker = rollouts.empty() ? m : m.withRollouts(rollouts);
  blocker.ai[2].block_chance = 1.0;
  blocker.ai[2].cover_chance = 1.0;
  blocker.ai[2].counter_wait = 0;
  return blocker;
}

// Curved against straight punches on the curve trials, against the passive guard and the
// blocking AI: prints one line per opponent and adds their members to the JSON.
void curveTrials(const Model& m, const Model& blocker, ThreadPool& pool, int trials, double distance,
                 nlohmann::ordered_json& json) {
  for (const bool blocking : {false, true}) {
    std::vector<PunchTrial> curved, straight;
    app::Progress progress(blocking ? "curved punch vs blocking AI" : "curved punch vs passive guard",
                           static_cast<std::uint64_t>(trials), app::stderrIsTerminal());
    for (int i = 0; i < trials; ++i) {
      curved.push_back(punchTrial(m, blocker, pool, i, blocking, distance, trialCurve(i), true));
      straight.push_back(punchTrial(m, blocker, pool, i, blocking, distance, trialCurve(i), false));
      progress.update(static_cast<std::uint64_t>(i + 1));
    }
    progress.finish();
    auto stats = [&](const std::vector<PunchTrial>& t, Curve c, double& rate, double& cm) {
      int n = 0, hits = 0;
      double sum = 0;
      for (int i = 0; i < trials; ++i)
        if (trialCurve(i) == c)
          ++n, hits += t[static_cast<std::size_t>(i)].scored, sum += t[static_cast<std::size_t>(i)].path_distance;
      rate = n ? double(hits) / n : 0;
      cm = n ? 100 * sum / n : 0;
    };
    const PunchSummary cs = summarize(curved), ss = summarize(straight);
    double hook_rate, hook_cm, upper_rate, upper_cm, s_hook_rate, s_hook_cm, s_upper_rate, s_upper_cm;
    stats(curved, Curve::Hook, hook_rate, hook_cm);
    stats(curved, Curve::Uppercut, upper_rate, upper_cm);
    stats(straight, Curve::Hook, s_hook_rate, s_hook_cm);
    stats(straight, Curve::Uppercut, s_upper_rate, s_upper_cm);
    const char* who = blocking ? "blocking AI:" : "passive guard:";
    std::printf(
        "  curved punch at %.2f m vs %-13s scoring hits %5.1f%% (hook %.0f%%, uppercut %.0f%%), fist's mean distance to the "
        "drawn path "
        "hook %.1f cm, uppercut %.1f cm; median impact %.2f m/s, median frames to hit %.0f\n",
        distance, who, 100 * cs.rate, 100 * hook_rate, 100 * upper_rate, hook_cm, upper_cm, cs.median_speed, cs.median_frames);
    std::printf(
        "  straight punch, same trials, vs %-13s scoring hits %5.1f%% (hook trials %.0f%%, uppercut trials %.0f%%), fist's mean "
        "distance to "
        "the drawn path hook %.1f cm, uppercut %.1f cm; median impact %.2f m/s, median frames to hit %.0f\n",
        who, 100 * ss.rate, 100 * s_hook_rate, 100 * s_upper_rate, s_hook_cm, s_upper_cm, ss.median_speed, ss.median_frames);
    json[blocking ? "curve_blocking" : "curve_passive"] = {{"hit_rate", cs.rate},
                                                           {"hook_hit_rate", hook_rate},
                                                           {"uppercut_hit_rate", upper_rate},
                                                           {"hook_path_distance_cm", hook_cm},
                                                           {"uppercut_path_distance_cm", upper_cm},
                                                           {"straight_hit_rate", ss.rate},
                                                           {"straight_hook_path_distance_cm", s_hook_cm},
                                                           {"straight_uppercut_path_distance_cm", s_upper_cm}};
  }
}

}  // namespace

QualitySummary measureQuality(const Model& m, const Model& reference, ThreadPool& pool, int trials) {
  const Model own_blocker = blockingAi(m), ref_blocker = blockingAi(reference);
  std::vector<double> err;
  std::vector<PunchTrial> passive, blocking, let_through;
  // The reference against itself: both ways are the same trials.
  const bool same = m.planner.rollouts == reference.planner.rollouts;
  app::Progress progress("quality trials", static_cast<std::uint64_t>((same ? 3 : 4) * trials), app::stderrIsTerminal());
  std::uint64_t done = 0;
  for (int i = 0; i < trials; ++i, progress.update(++done)) err.push_back(moveTrial(m, pool, i).end_error);
  for (int i = 0; i < trials; ++i, progress.update(++done))
    passive.push_back(punchTrial(m, own_blocker, pool, i, false, kPunchDistance));
  for (int i = 0; i < trials; ++i, progress.update(++done))
    blocking.push_back(punchTrial(m, ref_blocker, pool, i, true, kPunchDistance));
  for (int i = 0; i < trials && !same; ++i, progress.update(++done))
    let_through.push_back(punchTrial(reference, own_blocker, pool, i, true, kPunchDistance));
  progress.finish();
  const PunchSummary p = summarize(passive), b = summarize(blocking);
  return {100 * quantile(err, 0.5), 100 * quantile(err, 0.9), p.rate, b.rate, p.median_frames, b.median_frames,
          same ? b.rate : summarize(let_through).rate};
}

int runQualityBench(const std::vector<std::string>& args) {
  po::options_description opts("kumite-bench quality: how well the planner does the paper's tasks");
  opts.add_options()("help,h", "show this help")("trials", po::value<int>()->default_value(50)->value_name("N"),
                                                 "trials per task")(
      "threads", po::value<int>()->default_value(0)->value_name("N"), "planner threads (0: all cores)")(
      "only", po::value<std::string>()->value_name("TASK"), "run one task: move, punch, block or curve")(
      "distance", po::value<double>()->default_value(kPunchDistance)->value_name("M"),
      "punch trials: metres between the pelvises")(
      "blocker-rollouts", po::value<std::string>()->value_name("NAME"),
      "the blocking AI's planner uses [rollouts NAME] (default: [planner] rollouts, as the puncher's)")(
      "crouch", po::value<double>()->default_value(0.0)->value_name("M"),
      "punch and block trials: the puncher starts ducked this many metres (0 to the [crouch] travel) and stays there")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the results as JSON");
  app::addDataOption(opts);
  const auto vm = app::parseArgs(args, opts);
  if (vm.count("help")) {
    std::cout << opts << "\nSet-ups are fixed and described at the top of tools/bench/bench_quality.cpp and in README.md.\n";
    return 0;
  }
  const int trials = vm["trials"].as<int>();
  if (trials < 1 || trials > 100000) throw app::UsageError("--trials must be between 1 and 100000");
  const std::string only = vm.count("only") ? vm["only"].as<std::string>() : "";
  if (!only.empty() && only != "move" && only != "punch" && only != "block" && only != "curve")
    throw app::UsageError("--only must be move, punch, block or curve");
  const double distance = vm["distance"].as<double>();
  if (!(distance >= 0.5 && distance <= 2.0)) throw app::UsageError("--distance must be between 0.5 and 2.0 m");
  const Model m = app::loadModelFrom(vm);
  const double crouch = vm["crouch"].as<double>();
  if (!(crouch >= 0 && crouch <= -m.crouch.lower))
    throw app::UsageError("--crouch must be between 0 and " + std::to_string(-m.crouch.lower) +
                          " m (data/character.kv [crouch] lower)");
  ThreadPool pool(vm["threads"].as<int>());
  const std::string blocker_rollouts = vm.count("blocker-rollouts") ? vm["blocker-rollouts"].as<std::string>() : "";
  const Model blocker = [&] {
    try {
      return blockingAi(m, blocker_rollouts);
    } catch (const std::invalid_argument& e) {
      throw app::UsageError(std::string("--blocker-rollouts: ") + e.what());
    }
  }();
  nlohmann::ordered_json json = {{"trials", trials},
                                 {"cmaes",
                                  {{"sigma_punch", m.planner.cmaes_sigma_punch},
                                   {"sigma_move", m.planner.cmaes_sigma_move},
                                   {"rate_scale", m.planner.cmaes_rate_scale},
                                   {"covariance", m.planner.cmaes_diagonal ? "diagonal" : "full"}}}};
  std::printf(
      "quality: %d trials per task, CMA-ES sigma punch %.2f move %.2f, rate scale %.2f, %s covariance; rollouts %s, the "
      "blocking AI's %s\n",
      trials, m.planner.cmaes_sigma_punch, m.planner.cmaes_sigma_move, m.planner.cmaes_rate_scale,
      m.planner.cmaes_diagonal ? "diagonal" : "full", m.planner.rollouts.c_str(), blocker.planner.rollouts.c_str());
  json["rollouts"] = m.planner.rollouts;
  json["blocker_rollouts"] = blocker.planner.rollouts;
  if (only.empty() || only == "move") {
    std::vector<double> err, reached;
    app::Progress progress("move trials", static_cast<std::uint64_t>(trials), app::stderrIsTerminal());
    int never = 0;
    for (int i = 0; i < trials; ++i) {
      const MoveTrial t = moveTrial(m, pool, i);
      err.push_back(t.end_error);
      if (t.frames_to_sigma >= 0)
        reached.push_back(t.frames_to_sigma * m.paper.dt);
      else
        ++never;
      progress.update(static_cast<std::uint64_t>(i + 1));
    }
    progress.finish();
    const double p50 = quantile(err, 0.5) * 100, p90 = quantile(err, 0.9) * 100;
    const double t50 = reached.empty() ? -1 : quantile(reached, 0.5);
    std::printf(
        "  move:  hand error at task end median %.2f cm, p90 %.2f cm; within sigma_Move (%.0f cm) in %d/%d trials, median time "
        "%.3f s\n",
        p50, p90, m.paper.sigma_move * 100, trials - never, trials, t50);
    json["move"] = {
        {"error_median_cm", p50}, {"error_p90_cm", p90}, {"reached", trials - never}, {"time_to_sigma_median_s", t50}};
  }
  for (const bool blocking : {false, true}) {
    if (!only.empty() && only != (blocking ? "block" : "punch")) continue;
    std::vector<PunchTrial> t;
    app::Progress progress(blocking ? "punch vs blocking AI" : "punch vs passive guard", static_cast<std::uint64_t>(trials),
                           app::stderrIsTerminal());
    for (int i = 0; i < trials; ++i) {
      t.push_back(punchTrial(m, blocker, pool, i, blocking, distance, std::nullopt, false, crouch));
      progress.update(static_cast<std::uint64_t>(i + 1));
    }
    progress.finish();
    const PunchSummary s = summarize(t);
    std::printf(
        "  punch at %.2f m%s vs %-13s scoring hits %5.1f%% (head %.0f%%, chest %.0f%%; %.0f%% hit the other target instead, "
        "%.0f%% blocked), median impact %.2f m/s, median points %.0f, median frames to hit %.0f\n",
        distance, crouch > 0 ? (" ducked " + std::to_string(crouch).substr(0, 4) + " m").c_str() : "",
        blocking ? "blocking AI:" : "passive guard:", 100 * s.rate, 100 * s.head_rate, 100 * s.chest_rate, 100 * s.other_rate,
        100 * s.blocked_rate, s.median_speed, s.median_points, s.median_frames);
    json[blocking ? "punch_blocking" : "punch_passive"] = {{"crouch_m", crouch},
                                                           {"hit_rate", s.rate},
                                                           {"median_speed", s.median_speed},
                                                           {"median_points", s.median_points},
                                                           {"median_frames", s.median_frames},
                                                           {"head_rate", s.head_rate},
                                                           {"chest_rate", s.chest_rate},
                                                           {"other_target_rate", s.other_rate},
                                                           {"blocked_rate", s.blocked_rate}};
  }
  if (only.empty() || only == "curve") curveTrials(m, blocker, pool, trials, distance, json);
  if (vm.count("json")) app::writeJson(vm["json"].as<std::string>(), json);
  return 0;
}

}  // namespace kumite::bench
