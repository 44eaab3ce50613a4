#include "recorded_match.h"

#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include "../support.h"
#include "kumite/game/local_session.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/world.h"

namespace kumite::test {

StreamHeader recordedHeader(const Model& model, std::uint64_t seed) {
  StreamHeader h;
  h.program_version = "kumite test";
  h.model_hash = model.hash();
  h.seed = seed;
  h.start_distance = 0;
  h.names = {"ai one", "ai two"};
  h.hash_interval = 30;
  h.input_delay = 0;
  h.game_speed = 1.0f;
  return h;
}

namespace {

// Tasks that change every 20 frames, so batches carry both task flags.
std::array<FighterTasks, 2> scriptedTasks(std::uint32_t frame) {
  const std::uint32_t given = frame - frame % 20;
  std::array<FighterTasks, 2> t{};
  t[0][1] = Task::punch(given % 40 ? HitTarget::Head : HitTarget::Chest, given);
  t[1][0] = Task::move(Eigen::Vector3d(0.3, 0.1 * (given % 60) / 20.0, 1.2), given);
  return t;
}

std::unique_ptr<RecordedMatch> recordRandom(int frames, std::uint64_t seed, StreamBuilderConfig config) {
  const Model& model = builtinModel();
  World world(model);
  world.load(initialState(model));
  StreamBuilder builder(model, recordedHeader(model, seed), world.save(), config);
  auto match = std::make_unique<RecordedMatch>();
  for (int i = 0; i < frames && world.result() == MatchResult::Running; ++i) {
    const std::uint32_t f = world.frame();
    const std::array<Action, 2> a{scenarioAction(model, Scenario::Random, seed, 0, f),
                                  scenarioAction(model, Scenario::Random, seed, 1, f)};
    world.step(a[0], a[1]);
    builder.addFrame(a, scriptedTasks(f), world.save());
  }
  match->final_state = world.save();
  match->final_hash = match->final_state.hash(model);
  builder.finish(endOf(match->final_state, model, RecordEnd::FrameLimit, true, "recorded for a test"));
  match->entries = builder.take();
  return match;
}

std::unique_ptr<RecordedMatch> recordAi(int frames, std::uint64_t seed, StreamBuilderConfig config) {
  const Model& model = builtinModel();
  LocalSessionConfig cfg;
  cfg.player_is_ai = true;
  cfg.ai_level = 3;
  cfg.ai_level_second = 2;
  cfg.seed = seed;
  cfg.threads = 2;
  cfg.wall_clock_cap = false;
  LocalSession session(model, cfg);
  StreamBuilder builder(model, recordedHeader(model, seed), session.current(), config);
  auto match = std::make_unique<RecordedMatch>();
  for (int i = 0; i < frames && session.current().result == MatchResult::Running; ++i) {
    const std::array<FighterTasks, 2> tasks = session.tasks();
    session.stepBlocking();
    const MatchState& s = session.current();
    builder.addFrame({s.fighters[0].action, s.fighters[1].action}, tasks, s);
  }
  match->final_state = session.current();
  match->final_hash = match->final_state.hash(model);
  builder.finish(endOf(match->final_state, model, RecordEnd::FrameLimit, true, "recorded for a test"));
  match->entries = builder.take();
  return match;
}

}  // namespace

const RecordedMatch& recordedMatch(MatchSource source, int frames, std::uint64_t seed, StreamBuilderConfig config) {
  static std::mutex mutex;
  static std::map<std::tuple<MatchSource, int, std::uint64_t, std::size_t, std::uint32_t>, std::unique_ptr<RecordedMatch>> cache;
  const std::lock_guard lock(mutex);
  auto& slot = cache[{source, frames, seed, config.batch_frames, config.snapshot_interval}];
  if (!slot) slot = source == MatchSource::Ai ? recordAi(frames, seed, config) : recordRandom(frames, seed, config);
  return *slot;
}

}  // namespace kumite::test
