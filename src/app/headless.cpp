#include "headless.h"

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "game/record_keeper.h"
#include "kumite/game/local_session.h"
#include "kumite/sim/hash.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/world.h"
#include "publish_option.h"

namespace po = boost::program_options;

namespace kumite::app {
int runHeadless(const std::vector<std::string>& args) {
  po::options_description opts("kumite --headless: a match without a window");
  opts.add_options()("help,h", "show this help")("headless", "run without a window (this mode)")(
      "frames", po::value<long long>()->default_value(900)->value_name("N"), "frames to simulate (30 per second of game time)")(
      "seed", po::value<unsigned long long>()->default_value(1)->value_name("S"), "seed of the random scenario")(
      "scenario", po::value<std::string>()->default_value("random")->value_name("NAME"),
      "where the actions come from: random (seeded), sparring (scripted) or guard")(
      "distance", po::value<double>()->value_name("M"), "start distance between the fighters in metres (default: params.kv)")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the summary as JSON to FILE")(
      "progress", "show progress on stderr even when it is not a terminal")("quiet", "no progress output")(
      "ai", po::value<int>()->value_name("LEVEL"),
      "AI against AI: both fighters commanded by the AI at LEVEL (1-3), moved by the planner")(
      "ai2", po::value<int>()->value_name("LEVEL"), "with --ai: the second fighter's level (default: the same)")(
      "threads", po::value<int>()->default_value(0)->value_name("N"),
      "planner threads (0: all cores); results do not depend on it")(
      "record", po::value<std::string>()->value_name("FILE"),
      "save the match record to FILE (play it with 'kumite replay FILE')")(
      "publish", po::value<std::string>()->value_name("redis://HOST[:PORT]/MATCH"),
      "also append the match stream to Redis (kumite spectate redis://... watches it); Redis failing never stops the match");
  addDataOption(opts);
  const auto vm = parseArgs(args, opts);
  if (vm.count("help")) {
    std::cout << opts << "\nEnds with the line: frame=<N> hash=<16 hex digits> score=<a>:<b>\n";
    return 0;
  }
  const long long frames = vm["frames"].as<long long>();
  if (frames < 1 || frames > 100'000'000)
    throw UsageError("--frames must be between 1 and 100000000, got " + std::to_string(frames));
  const auto scenario = parseScenario(vm["scenario"].as<std::string>());
  if (!scenario) throw UsageError("--scenario must be random, sparring or guard, got '" + vm["scenario"].as<std::string>() + "'");
  const std::uint64_t seed = vm["seed"].as<unsigned long long>();
  const Model model = loadModelFrom(vm);
  double distance = model.physics.start_distance;
  if (vm.count("distance")) {
    distance = vm["distance"].as<double>();
    if (!(distance >= 0.4 && distance <= 3.0)) throw UsageError("--distance must be between 0.4 and 3.0 metres");
  }

  Progress progress("frames", static_cast<std::uint64_t>(frames),
                    !vm.count("quiet") && (vm.count("progress") || stderrIsTerminal()));
  // --record: the same record a window keeps, saved when the run ends however it ends.
  std::unique_ptr<RecordKeeper> keeper;
  const auto makeKeeper = [&](std::array<std::string, 2> names) {
    if (!vm.count("record")) return;
    RecorderSetup rs;
    rs.names = std::move(names);
    rs.seed = seed;
    rs.start_distance = distance;
    keeper = std::make_unique<RecordKeeper>(model, rs, RecordDestinations{vm["record"].as<std::string>(), std::nullopt},
                                            [](const std::string& m) { std::fprintf(stderr, "kumite: %s\n", m.c_str()); });
  };
  std::vector<Hit> hits;
  MatchState end;
  std::unique_ptr<MatchPublisher> publisher;
  const auto publishFrom = [&](const MatchState& start, const char* second) {
    if (!vm.count("publish")) return;
    StreamHeader h;
    h.program_version = "kumite --headless";
    h.model_hash = model.hash();
    h.seed = seed;
    h.start_distance = distance;
    h.names = {"first", second};
    h.game_speed = 1.0f;
    publisher = std::make_unique<MatchPublisher>(vm["publish"].as<std::string>(), model, h, start, vm.count("quiet") > 0);
  };
  if (vm.count("ai")) {
    const int level = vm["ai"].as<int>();
    const int level2 = vm.count("ai2") ? vm["ai2"].as<int>() : level;
    if (level < 1 || level > 3 || level2 < 1 || level2 > 3) throw UsageError("--ai and --ai2 take a level from 1 to 3");
    const int threads = vm["threads"].as<int>();
    if (threads < 0 || threads > 256) throw UsageError("--threads must be between 0 and 256");
    LocalSessionConfig cfg;
    cfg.player_is_ai = true;
    cfg.ai_level = level;
    cfg.ai_level_second = level2;
    cfg.seed = seed;
    cfg.start_distance = distance;
    cfg.threads = threads;
    cfg.wall_clock_cap = false;  // budgets in generations: the same line on every run
    makeKeeper({"AI level " + std::to_string(level), "AI level " + std::to_string(level2)});
    LocalSession session(model, cfg);
    if (keeper) session.setObserver(keeper.get());
    publishFrom(session.current(), "second");
    for (long long i = 0; i < frames && session.current().result == MatchResult::Running; ++i) {
      const std::array<FighterTasks, 2> tasks = session.tasks();
      session.stepBlocking();
      const MatchState& s = session.current();
      if (publisher) publisher->frame({s.fighters[0].action, s.fighters[1].action}, tasks, s);
      for (const auto& e : session.pollEvents())
        if (e.kind == SessionEvent::Kind::Hit) hits.push_back(e.hit);
      progress.update(static_cast<std::uint64_t>(i + 1));
    }
    end = session.current();
    if (keeper) keeper->keep(RecordEnd::FrameLimit, "stopped after frame " + std::to_string(end.frame));
    session.setObserver(nullptr);
  } else {
    World world(model);
    world.load(initialState(model, distance));
    makeKeeper({std::string(scenarioName(*scenario)) + " 1", std::string(scenarioName(*scenario)) + " 2"});
    if (keeper) keeper->started(world.save(), 1.0, false);
    publishFrom(world.save(), "second");
    for (long long i = 0; i < frames && world.result() == MatchResult::Running; ++i) {
      const std::uint32_t f = world.frame();
      const std::array<Action, 2> a{scenarioAction(model, *scenario, seed, 0, f), scenarioAction(model, *scenario, seed, 1, f)};
      const FrameEvents ev = world.step(a[0], a[1]);
      if (keeper) keeper->stepped(a, {}, world.save());
      if (publisher) publisher->frame(a, {}, world.save());
      hits.insert(hits.end(), ev.hits.begin(), ev.hits.end());
      progress.update(static_cast<std::uint64_t>(i + 1));
    }
    end = world.save();
    if (keeper) keeper->keep(RecordEnd::FrameLimit, "stopped after frame " + std::to_string(end.frame));
  }
  progress.finish();
  if (publisher)
    publisher->finish(
        endOf(end, model, end.result == MatchResult::Running ? RecordEnd::FrameLimit : RecordEnd::MatchOver, true,
              end.result == MatchResult::Running ? "stopped after frame " + std::to_string(end.frame) : "match over"));
  const std::string hash = hashHex(end.hash(model));
  if (vm.count("json")) {
    nlohmann::ordered_json hit_list = nlohmann::ordered_json::array();
    for (const Hit& h : hits)
      hit_list.push_back({{"frame", h.frame},
                          {"fighter", h.fighter},
                          {"hand", h.hand == 0 ? "left" : "right"},
                          {"target", h.target == HitTarget::Head ? "head" : "chest"},
                          {"speed", h.speed},
                          {"points", h.points}});
    writeJson(vm["json"].as<std::string>(), nlohmann::ordered_json{{"frame", end.frame},
                                                                   {"hash", hash},
                                                                   {"score", {end.fighters[0].score, end.fighters[1].score}},
                                                                   {"result", resultName(end.result)},
                                                                   {"seed", seed},
                                                                   {"scenario", scenarioName(*scenario)},
                                                                   {"distance", distance},
                                                                   {"model_hash", hashHex(model.hash())},
                                                                   {"hits", hit_list}});
  }
  std::printf("frame=%u hash=%s score=%d:%d\n", end.frame, hash.c_str(), end.fighters[0].score, end.fighters[1].score);
  return 0;
}

}  // namespace kumite::app
