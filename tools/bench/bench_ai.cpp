// kumite-bench ai: the AI levels against each other (round robin, both sides) or against a
// scripted player (--versus), through the local session as in a headless match. Besides the
// points it watches every match as a spectator would:
// - chest-to-chest distance: between the two torso centres, per frame (median printed);
// - clinch: a frame where an arm bone of one fighter touches an arm bone of the other
//   (capsules within 5 mm) while neither fighter has a punch under way;
// - punches it could have seen coming: an opponent punch whose fist the screen showed closing
//   on the AI's head or chest (control/ai.h readThreat) at least reaction_frames + 1 frames
//   before the punch ended (landed or ran out); "stopped" = of those, the share that did
//   not score;
// - punches thrown, blocked, and where the hits land: per fighter, the punches it started, those
//   that ended blocked (control/task.h: its hand struck an arm of the other), and the pelvis
//   gap (rail distance) at each of its scoring hits, to tell hits taken at home from hits taken
//   while stepping in.

#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../../src/app/cli.h"
#include "bench_common.h"
#include "bench_control.h"
#include "kumite/control/ai.h"
#include "kumite/game/local_session.h"
#include "kumite/sim/geometry.h"
#include "scripted_player.h"

namespace po = boost::program_options;

namespace kumite::bench {
namespace {

constexpr double kClinchContact = 0.005;  // m between arm capsules

// What the watcher counts of one match.
struct Watch {
  std::vector<double> chest_distance;
  int frames = 0, clinch = 0;
  std::array<int, 2> seen{}, stopped{};        // [f]: punches fighter f could have seen coming, and those that did not score
  std::array<int, 2> thrown{};                 // [f]: punches fighter f started
  std::array<int, 2> blocked{};                // [f]: of those, the ones that ended blocked
  std::array<std::vector<double>, 2> hit_gap;  // [f]: pelvis gap at each of fighter f's scoring hits
};

// One punch of one hand, as the watcher follows it.
struct PunchWatch {
  bool live = false;
  Task task;                         // the punch, as given
  std::int64_t first_incoming = -1;  // first frame the screen showed its fist closing in
  bool scored = false;
};

class Watcher {
 public:
  Watcher(const Model& m, std::array<int, 2> reaction) : m_(m), world_(m), life_(m), reaction_(reaction) {}

  // After each step: the state and tasks now, and the hits of the step.
  void frame(const MatchState& s, const std::array<FighterTasks, 2>& tasks, const std::vector<SessionEvent>& events, Watch& w) {
    world_.load(s);
    const Screen screen = Screen::of(world_);
    w.chest_distance.push_back((world_.boneCenter(0, m_.torso) - world_.boneCenter(1, m_.torso)).norm());
    ++w.frames;
    const double gap = std::abs(world_.boneCenter(0, m_.pelvis).x() - world_.boneCenter(1, m_.pelvis).x());
    for (const SessionEvent& e : events)
      if (e.kind == SessionEvent::Kind::Hit) w.hit_gap[static_cast<std::size_t>(e.hit.fighter)].push_back(gap);
    bool punch_on = false;
    for (int a = 0; a < 2; ++a)
      for (int h = 0; h < 2; ++h) {
        const Task& t = tasks[static_cast<std::size_t>(a)][static_cast<std::size_t>(h)];
        PunchWatch& p = punches_[static_cast<std::size_t>(a)][static_cast<std::size_t>(h)];
        for (const SessionEvent& e : events)
          if (e.kind == SessionEvent::Kind::Hit && e.hit.fighter == a && e.hit.hand == h && p.live) p.scored = true;
        const bool is_punch = t.kind == TaskKind::Punch && life_.active(t, s.frame);
        punch_on |= is_punch;
        if (p.live && (!is_punch || t.start_frame != p.task.start_frame)) {
          const HandState& hand = s.fighters[static_cast<std::size_t>(a)].hands[static_cast<std::size_t>(h)];
          w.blocked[static_cast<std::size_t>(a)] += !p.scored && TaskLifecycle::blocked(p.task, hand);
          close(a, h, s.frame, w);
        }
        if (is_punch && !p.live) {
          p = PunchWatch{true, t, -1, false};
          ++w.thrown[static_cast<std::size_t>(a)];
        }
        if (p.live && p.first_incoming < 0 &&
            readThreat(screen.fighters[static_cast<std::size_t>(a)], h, screen.fighters[static_cast<std::size_t>(1 - a)], 0)
                .incoming)
          p.first_incoming = s.frame;
      }
    if (!punch_on && armsTouch()) ++w.clinch;
  }

  void finish(std::uint32_t frame, Watch& w) {
    for (int a = 0; a < 2; ++a)
      for (int h = 0; h < 2; ++h)
        if (punches_[static_cast<std::size_t>(a)][static_cast<std::size_t>(h)].live) close(a, h, frame, w);
  }

 private:
  void close(int a, int h, std::uint32_t end, Watch& w) {
    PunchWatch& p = punches_[static_cast<std::size_t>(a)][static_cast<std::size_t>(h)];
    const auto d = static_cast<std::size_t>(1 - a);
    if (p.first_incoming >= 0 && p.first_incoming + reaction_[d] + 1 <= static_cast<std::int64_t>(end)) {
      ++w.seen[d];
      w.stopped[d] += !p.scored;
    }
    p.live = false;
  }

  bool armsTouch() const {
    for (int h0 = 0; h0 < 2; ++h0)
      for (int h1 = 0; h1 < 2; ++h1)
        for (int b0 = m_.hand[static_cast<std::size_t>(h0)]; b0 > 0 && b0 != m_.torso;
             b0 = m_.bones[static_cast<std::size_t>(b0)].parent)
          for (int b1 = m_.hand[static_cast<std::size_t>(h1)]; b1 > 0 && b1 != m_.torso;
               b1 = m_.bones[static_cast<std::size_t>(b1)].parent)
            if (capsuleDistance(world_.boneCapsule(0, b0), world_.boneCapsule(1, b1)) < kClinchContact) return true;
    return false;
  }

  const Model& m_;
  World world_;
  TaskLifecycle life_;
  std::array<int, 2> reaction_;
  std::array<std::array<PunchWatch, 2>, 2> punches_{};
};

// Plays one match of `frames` frames; `script` non-empty: fighter 0 is that scripted player
// (reaction 0 for the watcher), fighter 1 the AI at `levels[1]`.
MatchState play(const Model& m, LocalSessionConfig cfg, const std::string& script, int frames, Watch& w) {
  LocalSession session(m, cfg);
  const std::array<int, 2> levels{script.empty() ? cfg.ai_level : 0, script.empty() ? cfg.ai_level_second : cfg.ai_level};
  std::array<int, 2> reaction{};
  for (int f = 0; f < 2; ++f)
    reaction[static_cast<std::size_t>(f)] =
        levels[static_cast<std::size_t>(f)] > 0
            ? m.ai[static_cast<std::size_t>(levels[static_cast<std::size_t>(f)] - 1)].reaction_frames
            : 0;
  Watcher watcher(m, reaction);
  World world(m);
  for (int f = 0; f < frames; ++f) {
    if (!script.empty()) {
      world.load(session.current());
      scriptedClicks(script, session, world);
    }
    const bool running = session.stepBlocking();
    watcher.frame(session.current(), session.tasks(), session.pollEvents(), w);
    if (!running) break;
  }
  watcher.finish(session.current().frame, w);
  return session.current();
}

struct Tally {
  int points_a = 0, points_b = 0, wins_a = 0, wins_b = 0, draws = 0, hits_a = 0, hits_b = 0;
  Watch watch;
  void add(const FighterState& fa, const FighterState& fb) {
    const int a = fa.score, b = fb.score;
    points_a += a;
    points_b += b;
    hits_a += fa.hits;
    hits_b += fb.hits;
    wins_a += a > b;
    wins_b += b > a;
    draws += a == b;
  }
};

void merge(Watch& into, const Watch& w) {
  into.chest_distance.insert(into.chest_distance.end(), w.chest_distance.begin(), w.chest_distance.end());
  into.frames += w.frames;
  into.clinch += w.clinch;
  for (std::size_t f = 0; f < 2; ++f) {
    into.thrown[f] += w.thrown[f];
    into.blocked[f] += w.blocked[f];
    into.hit_gap[f].insert(into.hit_gap[f].end(), w.hit_gap[f].begin(), w.hit_gap[f].end());
  }
}

std::string pct(int part, int whole) {
  char b[32];
  if (whole)
    std::snprintf(b, sizeof b, "%.0f%% of %d", 100.0 * part / whole, whole);
  else
    std::snprintf(b, sizeof b, "none of 0");
  return b;
}

// A median in metres, or "-" for no hits.
std::string metres(const std::vector<double>& v) {
  if (v.empty()) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f m", quantile(v, 0.5));
  return b;
}

}  // namespace

int runAiBench(const std::vector<std::string>& args) {
  po::options_description opts(
      "kumite-bench ai: round robin of the AI levels (each pair plays both sides), or each level against a scripted player");
  opts.add_options()("help,h", "show this help")("frames", po::value<int>()->default_value(600)->value_name("N"),
                                                 "frames per match")(
      "matches", po::value<int>()->default_value(2)->value_name("K"), "matches per pair and side (per level with --versus)")(
      "versus", po::value<std::string>()->value_name("PLAYER"),
      "play each level against a scripted player: spam, steady, turtle or idle")(
      "levels", po::value<std::string>()->default_value("123")->value_name("DIGITS"),
      "with --versus: the levels to play, e.g. 3 or 23")("pairs",
                                                         po::value<std::string>()->default_value("21,32,31")->value_name("LIST"),
                                                         "round robin: the pairs to play, higher level first, e.g. 32 or 21,31")(
      "threads", po::value<int>()->default_value(0)->value_name("N"), "planner threads (0: all cores)")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the results as JSON");
  app::addDataOption(opts);
  const auto vm = app::parseArgs(args, opts);
  if (vm.count("help")) {
    std::cout << opts
              << "\nScripted players (tools/bench/scripted_player.h): spam = a punch every 0.4 s, hands and targets in turn; "
                 "steady = one a second;\n"
                 "turtle = both hands covering, a punch every 2 s; idle = nothing. None steps on the rail.\n";
    return 0;
  }
  const int frames = vm["frames"].as<int>(), matches = vm["matches"].as<int>();
  if (frames < 30 || matches < 1) throw app::UsageError("--frames must be >= 30 and --matches >= 1");
  const std::string versus = vm.count("versus") ? vm["versus"].as<std::string>() : "";
  if (!versus.empty() && std::find(scriptedPlayers().begin(), scriptedPlayers().end(), versus) == scriptedPlayers().end())
    throw app::UsageError("--versus must be spam, steady, turtle or idle, got '" + versus + "'");
  std::vector<int> levels;
  for (char c : vm["levels"].as<std::string>()) {
    if (c < '1' || c > '3') throw app::UsageError("--levels takes digits 1 to 3, e.g. 123");
    levels.push_back(c - '0');
  }
  std::vector<std::pair<int, int>> pairs;
  {
    std::stringstream list(vm["pairs"].as<std::string>());
    for (std::string p; std::getline(list, p, ',');) {
      if (p.size() != 2 || p[0] < '1' || p[0] > '3' || p[1] < '1' || p[1] >= p[0])
        throw app::UsageError("--pairs takes pairs of levels, higher first, e.g. 21,32,31; got '" + p + "'");
      pairs.emplace_back(p[0] - '0', p[1] - '0');
    }
  }
  const Model m = app::loadModelFrom(vm);
  nlohmann::ordered_json json = {{"frames", frames}, {"matches", matches}};
  std::array<int, 3> seen{}, stopped{};  // per level, over every match it played
  Watch all;
  auto level_line = [&](int lv) {
    std::printf("  level %d: stopped %s punches it could have seen coming\n", lv,
                pct(stopped[static_cast<std::size_t>(lv - 1)], seen[static_cast<std::size_t>(lv - 1)]).c_str());
  };
  auto base = [&](std::uint64_t seed) {
    LocalSessionConfig cfg;
    cfg.seed = seed;
    cfg.threads = vm["threads"].as<int>();
    cfg.wall_clock_cap = false;
    return cfg;
  };

  if (!versus.empty()) {
    const int total = static_cast<int>(levels.size()) * matches;
    app::Progress progress("matches", static_cast<std::uint64_t>(total), app::stderrIsTerminal());
    int done = 0;
    std::printf("ai versus %s: %d frames per match, %d matches per level (the scripted player is the first fighter)\n",
                versus.c_str(), frames, matches);
    std::printf("%6s %10s %10s %8s %8s %8s %8s %8s  %s\n", "level", "points ai", "points pl", "hits ai", "hits pl", "ai wins",
                "pl wins", "draws", "result");
    json["versus"] = versus;
    json["levels"] = nlohmann::ordered_json::array();
    for (std::size_t li = 0; li < levels.size(); ++li) {
      const int lv = levels[li];
      Tally t;
      for (int k = 0; k < matches; ++k) {
        LocalSessionConfig cfg = base(500 + static_cast<std::uint64_t>(k) * 7 + static_cast<std::uint64_t>(lv) * 100);
        cfg.local_fighter = 0;
        cfg.ai_level = lv;
        Watch w;
        const MatchState s = play(m, cfg, versus, frames, w);
        t.add(s.fighters[1], s.fighters[0]);
        seen[static_cast<std::size_t>(lv - 1)] += w.seen[1];
        stopped[static_cast<std::size_t>(lv - 1)] += w.stopped[1];
        merge(t.watch, w);
        progress.update(static_cast<std::uint64_t>(++done));
      }
      const char* result = t.points_a > t.points_b ? "AI ahead" : t.points_a < t.points_b ? "player ahead" : "even";
      std::printf("%6d %10d %10d %8d %8d %8d %8d %8d  %s\n", lv, t.points_a, t.points_b, t.hits_a, t.hits_b, t.wins_a, t.wins_b,
                  t.draws, result);
      merge(all, t.watch);
      const std::vector<double>& gap_ai = t.watch.hit_gap[1];
      const std::vector<double>& gap_pl = t.watch.hit_gap[0];
      std::printf(
          "         punches thrown ai %d (%d blocked), player %d (%d blocked); hits land at a pelvis gap of (median) ai %s, "
          "player %s\n",
          t.watch.thrown[1], t.watch.blocked[1], t.watch.thrown[0], t.watch.blocked[0], metres(gap_ai).c_str(),
          metres(gap_pl).c_str());
      json["levels"].push_back(
          {{"level", lv},
           {"points_ai", t.points_a},
           {"points_player", t.points_b},
           {"hits_ai", t.hits_a},
           {"hits_player", t.hits_b},
           {"wins_ai", t.wins_a},
           {"wins_player", t.wins_b},
           {"draws", t.draws},
           {"thrown_ai", t.watch.thrown[1]},
           {"thrown_player", t.watch.thrown[0]},
           {"blocked_ai", t.watch.blocked[1]},
           {"blocked_player", t.watch.blocked[0]},
           {"hit_gap_median_ai_m", gap_ai.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(quantile(gap_ai, 0.5))},
           {"hit_gap_median_player_m", gap_pl.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(quantile(gap_pl, 0.5))},
           {"seen", seen[static_cast<std::size_t>(lv - 1)]},
           {"stopped", stopped[static_cast<std::size_t>(lv - 1)]}});
    }
    progress.finish();
    for (int lv : levels) level_line(lv);
  } else {
    const int total = static_cast<int>(pairs.size()) * 2 * matches;
    app::Progress progress("matches", static_cast<std::uint64_t>(total), app::stderrIsTerminal());
    int done = 0;
    std::printf("ai round robin: %d frames per match, %d matches per pair and side\n", frames, matches);
    std::printf("%7s %7s %12s %12s %8s %8s %8s %8s %8s\n", "higher", "lower", "points hi", "points lo", "hits hi", "hits lo",
                "hi wins", "lo wins", "draws");
    json["pairs"] = nlohmann::ordered_json::array();
    for (std::size_t pi = 0; pi < pairs.size(); ++pi) {
      const auto [hi, lo] = pairs[pi];
      const std::uint64_t pair_seed = hi == 2 ? 0 : lo == 2 ? 1 : 2;  // the seeds of the full round robin's order 21, 32, 31
      Tally t;
      for (int side = 0; side < 2; ++side)
        for (int k = 0; k < matches; ++k) {
          LocalSessionConfig cfg =
              base(100 + static_cast<std::uint64_t>(k) * 7 + pair_seed * 1000 + static_cast<std::uint64_t>(side) * 31);
          cfg.player_is_ai = true;
          cfg.local_fighter = 0;
          cfg.ai_level = side == 0 ? hi : lo;
          cfg.ai_level_second = side == 0 ? lo : hi;
          Watch w;
          const MatchState s = play(m, cfg, "", frames, w);
          const auto us = static_cast<std::size_t>(side);
          t.add(s.fighters[us], s.fighters[1 - us]);
          for (int f = 0; f < 2; ++f) {
            const int lv = f == 0 ? cfg.ai_level : cfg.ai_level_second;
            seen[static_cast<std::size_t>(lv - 1)] += w.seen[static_cast<std::size_t>(f)];
            stopped[static_cast<std::size_t>(lv - 1)] += w.stopped[static_cast<std::size_t>(f)];
          }
          merge(t.watch, w);
          progress.update(static_cast<std::uint64_t>(++done));
        }
      std::printf("%7d %7d %12d %12d %8d %8d %8d %8d %8d\n", hi, lo, t.points_a, t.points_b, t.hits_a, t.hits_b, t.wins_a,
                  t.wins_b, t.draws);
      merge(all, t.watch);
      json["pairs"].push_back({{"higher", hi},
                               {"lower", lo},
                               {"points_higher", t.points_a},
                               {"points_lower", t.points_b},
                               {"hits_higher", t.hits_a},
                               {"hits_lower", t.hits_b},
                               {"wins_higher", t.wins_a},
                               {"wins_lower", t.wins_b},
                               {"draws", t.draws}});
    }
    progress.finish();
    for (int lv : {1, 2, 3}) level_line(lv);
  }
  const double median = quantile(all.chest_distance, 0.5);
  const double clinch = all.frames ? static_cast<double>(all.clinch) / all.frames : 0;
  std::printf(
      "  chest-to-chest distance median %.2f m (p10 %.2f, p90 %.2f); clinch (arms touching, no punch under way) %.1f%% of %d "
      "frames\n",
      median, quantile(all.chest_distance, 0.1), quantile(all.chest_distance, 0.9), 100 * clinch, all.frames);
  json["chest_distance_median_m"] = median;
  json["clinch_share"] = clinch;
  json["seen"] = seen;
  json["stopped"] = stopped;
  if (vm.count("json")) app::writeJson(vm["json"].as<std::string>(), json);
  return 0;
}

}  // namespace kumite::bench
