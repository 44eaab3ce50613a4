// kumite-desync synctest: GGPO's SyncTest in one process. A seeded match is stepped frame by
// frame in a main World; every frame the harness
//   1. round-trips the state through its bytes (toBytes, fromBytes: same state, same bytes),
//   2. loads it into a freshly built World, checks save() gives it back, steps the frame's
//      actions and compares with the main World's next state,
//   3. does the same in a long-lived World with a different history (it was last used for
//      the rollback below, at another frame),
//   4. rolls back --check-distance K frames: loads the state of K frames ago into that World
//      and re-simulates the K frames, comparing with the main World's state.
// The first difference stops the run: frame, check, the fields that differ (fighter, bone or
// joint, quantity, both values), and both states dumped as text.

#include <deque>
#include <iostream>
#include <memory>
#include <optional>

#include "common.h"
#include "kumite/game/local_session.h"
#include "kumite/sim/hash.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/state_diff.h"
#include "kumite/sim/state_fields.h"
#include "kumite/sim/world.h"

namespace po = boost::program_options;

namespace kumite::desync {
namespace {

// Where both fighters' actions come from: a seeded scenario, or two AI commanders with their
// planners (a LocalSession; its own World is one more copy the main World must agree with).
class ActionSource {
 public:
  ActionSource(const Model& m, Scenario scenario, std::uint64_t seed, std::optional<std::array<int, 2>> ai, int threads,
               double distance)
      : model_(m), scenario_(scenario), seed_(seed) {
    if (!ai) return;
    LocalSessionConfig c;
    c.player_is_ai = true;
    c.ai_level = (*ai)[0];
    c.ai_level_second = (*ai)[1];
    c.seed = seed;
    c.start_distance = distance;
    c.threads = threads;
    c.wall_clock_cap = false;  // generations only: the same actions on every run
    session_ = std::make_unique<LocalSession>(m, c);
  }
  /// Both actions of frame `s.frame`; for the AI, also the session's state after the frame.
  std::array<Action, 2> next(const MatchState& s, std::optional<MatchState>& session_state) {
    if (!session_)
      return {scenarioAction(model_, scenario_, seed_, 0, s.frame), scenarioAction(model_, scenario_, seed_, 1, s.frame)};
    session_->stepBlocking();
    session_state = session_->current();
    return {session_state->fighters[0].action, session_state->fighters[1].action};  // the actions it applied
  }
  std::string describe() const { return session_ ? "AI commanders with planners" : scenarioName(scenario_) + " actions"; }

 private:
  const Model& model_;
  Scenario scenario_;
  std::uint64_t seed_;
  std::unique_ptr<LocalSession> session_;
};

struct Failure {
  std::uint32_t frame = 0;
  std::string check;
  MatchState expected, got;
};

std::array<int, 2> parseAi(const std::string& text) {
  const auto comma = text.find(',');
  auto level = [&](const std::string& t) {
    if (t.size() != 1 || t[0] < '1' || t[0] > '3') throw app::UsageError("--ai takes levels A,B from 1 to 3, got '" + text + "'");
    return t[0] - '0';
  };
  if (comma == std::string::npos) return {level(text), level(text)};
  return {level(text.substr(0, comma)), level(text.substr(comma + 1))};
}

}  // namespace

int runSynctest(const std::vector<std::string>& args) {
  po::options_description o("kumite-desync synctest: save, load, roll back and re-simulate every frame of a seeded match");
  o.add_options()("help,h", "show this help")("frames", po::value<long long>()->default_value(300)->value_name("N"),
                                              "frames to check")(
      "seed", po::value<unsigned long long>()->default_value(1)->value_name("S"),
      "seed of the actions (and of the AIs' planners)")(
      "scenario", po::value<std::string>()->default_value("random")->value_name("NAME"),
      "bare actions: random, sparring or guard")("ai", po::value<std::string>()->value_name("A,B"),
                                                 "planners with AI commanders of levels A and B (1-3) instead of bare actions")(
      "threads", po::value<int>()->default_value(0)->value_name("N"),
      "planner threads with --ai (0: all cores; results do not depend on it)")(
      "check-distance", po::value<int>()->default_value(8)->value_name("K"),
      "frames rolled back and re-simulated every frame (1-120)")("distance", po::value<double>()->value_name("M"),
                                                                 "start distance between the fighters, m (default: params.kv)")(
      "inject", po::value<std::string>()->value_name("FIELD:EPS:FRAME"),
      "test the test: add EPS to FIELD right after the fresh World's load at FRAME (kumite-desync fields lists the names)")(
      "dump-dir", po::value<std::string>()->default_value(".")->value_name("DIR"), "where both states are written on a failure");
  addReportOptions(o);
  app::addDataOption(o);
  const auto vm = app::parseArgs(args, o);
  if (vm.count("help")) {
    std::cout << o
              << "\nPrints one line per check kind and the final line frame=<N> hash=<16 hex> score=<a>:<b>;\n"
                 "on a failure, the first failing frame, the check and every differing field. Exit 0 passed, 1 failed.\n";
    return 0;
  }
  const long long frames = vm["frames"].as<long long>();
  if (frames < 1 || frames > 10'000'000) throw app::UsageError("--frames must be 1 to 10000000");
  const int k = vm["check-distance"].as<int>();
  if (k < 1 || k > 120) throw app::UsageError("--check-distance must be 1 to 120 frames");
  const auto scenario = parseScenario(vm["scenario"].as<std::string>());
  if (!scenario) throw app::UsageError("--scenario must be random, sparring or guard");
  std::optional<std::array<int, 2>> ai;
  if (vm.count("ai")) ai = parseAi(vm["ai"].as<std::string>());
  const int threads = vm["threads"].as<int>();
  if (threads < 0 || threads > 256) throw app::UsageError("--threads must be 0 to 256");
  const Model model = app::loadModelFrom(vm);
  double distance = model.physics.start_distance;
  if (vm.count("distance")) {
    distance = vm["distance"].as<double>();
    if (!(distance >= 0.4 && distance <= 3.0)) throw app::UsageError("--distance must be between 0.4 and 3.0 metres");
  }
  std::optional<FieldPerturbation> inject;
  if (vm.count("inject")) {
    try {
      inject = parseFieldPerturbation(vm["inject"].as<std::string>(), model, true);
    } catch (const std::invalid_argument& e) {
      throw app::UsageError(std::string("--inject: ") + e.what());
    }
  }
  if (inject && inject->frame >= frames)
    throw app::UsageError("--inject: frame " + std::to_string(inject->frame) + " is never checked (the run checks frames 0 to " +
                          std::to_string(frames - 1) + ")");
  const std::uint64_t seed = vm["seed"].as<unsigned long long>();

  ActionSource source(model, *scenario, seed, ai, threads, distance);
  World main_world(model), other(model);
  MatchState cur = initialState(model, distance);
  main_world.load(cur);
  std::deque<MatchState> history{cur};       // the last K+1 states
  std::deque<std::array<Action, 2>> inputs;  // the actions of the last K frames
  std::optional<Failure> failure;
  long long counts[5] = {};  // bytes, fresh, other, rollback, session
  app::Progress progress("synctest frames", static_cast<std::uint64_t>(frames), showProgress(vm));
  auto compare = [&](const char* check, const MatchState& expected, const MatchState& got) {
    if (failure || expected == got) return true;
    failure = Failure{expected.frame, check, expected, got};
    return false;
  };
  long long done = 0;
  for (; done < frames && !failure && cur.result == MatchResult::Running; ++done) {
    std::optional<MatchState> session_state;
    const std::array<Action, 2> in = source.next(cur, session_state);
    // 1. The bytes.
    const auto bytes = cur.toBytes(model);
    const MatchState back = MatchState::fromBytes(bytes, model);
    if (!compare("bytes round trip (toBytes, fromBytes)", cur, back)) break;
    if (back.toBytes(model) != bytes) {
      failure = Failure{cur.frame, "bytes round trip gives other bytes", cur, back};
      break;
    }
    ++counts[0];
    // The main World steps the frame.
    main_world.step(in[0], in[1]);
    const MatchState next = main_world.save();
    // 2. A fresh World.
    {
      World fresh(model);
      fresh.load(cur);
      if (inject && inject->frame == static_cast<std::int64_t>(cur.frame)) {
        MatchState bad = cur;
        perturbStateField(bad, model, inject->key, inject->eps);
        fresh.load(bad);  // a load that got one field wrong
      }
      if (!compare("fresh World: load, then save", cur, fresh.save())) break;
      fresh.step(in[0], in[1]);
      if (!compare("fresh World: load, step", next, fresh.save())) break;
      ++counts[1];
    }
    // 3. The World with another history.
    other.load(cur);
    other.step(in[0], in[1]);
    if (!compare("World with another history: load, step", next, other.save())) break;
    ++counts[2];
    // 4. Roll back K frames and re-simulate.
    history.push_back(next);
    inputs.push_back(in);
    while (history.size() > static_cast<std::size_t>(k) + 1) history.pop_front();
    while (inputs.size() > static_cast<std::size_t>(k)) inputs.pop_front();
    if (inputs.size() == static_cast<std::size_t>(k)) {
      other.load(history.front());
      for (const auto& a : inputs) other.step(a[0], a[1]);
      if (!compare("rollback and re-simulation", next, other.save())) break;
      ++counts[3];
    }
    // 5. The AI session's own World.
    if (session_state) {
      if (!compare("the AI session's World", next, *session_state)) break;
      ++counts[4];
    }
    cur = next;
    progress.update(static_cast<std::uint64_t>(done + 1));
  }
  progress.finish();

  nlohmann::ordered_json j = {{"subcommand", "synctest"},
                              {"seed", seed},
                              {"frames", done},
                              {"actions", ai ? "ai" : scenarioName(*scenario)},
                              {"check_distance", k},
                              {"checks",
                               {{"bytes_round_trip", counts[0]},
                                {"fresh_world", counts[1]},
                                {"other_history_world", counts[2]},
                                {"rollback", counts[3]},
                                {"ai_session", counts[4]}}}};
  if (ai) j["ai"] = {(*ai)[0], (*ai)[1]};
  if (inject) j["inject"] = {{"field", inject->key}, {"eps", inject->eps}, {"frame", inject->frame}};
  std::cout << "synctest: " << done << " frames of " << source.describe() << ", seed " << seed << ", check distance " << k
            << "\n";
  if (failure) {
    std::cout << "FAILED at frame " << failure->frame << ": " << failure->check << "\n";
    const auto lines = describeDifferences(failure->expected, failure->got, model, 24);
    for (const std::string& l : lines) std::cout << "  " << l << "\n";
    const auto paths = dumpStates(vm["dump-dir"].as<std::string>(), "synctest-frame" + std::to_string(failure->frame),
                                  failure->expected, "expected", failure->got, "got", model);
    std::cout << "  both states: " << paths[0] << " " << paths[1] << "  (kumite-desync diff " << paths[0] << " " << paths[1]
              << ")\n";
    j["passed"] = false;
    j["failure"] = {{"frame", failure->frame},
                    {"check", failure->check},
                    {"differences", differencesJson(failure->expected, failure->got, model)},
                    {"dumps", paths}};
    writeJsonIfAsked(vm, j);
    return kFailed;
  }
  std::cout << "  bytes round trip: " << counts[0] << " frames\n  fresh World: " << counts[1]
            << " frames\n  World with another history: " << counts[2] << " frames\n  rollback of " << k
            << " frames: " << counts[3] << " frames\n";
  if (ai) std::cout << "  the AI session's World: " << counts[4] << " frames\n";
  std::cout << "passed: every state matched bit for bit\n" << finalLine(cur, model) << "\n";
  j["passed"] = true;
  j["final"] = {{"frame", cur.frame}, {"hash", hashHex(cur.hash(model))}};
  writeJsonIfAsked(vm, j);
  return kPassed;
}

}  // namespace kumite::desync
