#include "game/record_keeper.h"

#include "game/replay_folder.h"

namespace kumite {

RecordKeeper::RecordKeeper(const Model& model, RecorderSetup setup, RecordDestinations to,
                           std::function<void(const std::string&)> log)
    : recorder_(model, std::move(setup)), to_(std::move(to)), log_(std::move(log)) {}

RecordKeeper::~RecordKeeper() = default;

void RecordKeeper::started(const MatchState& state, double game_speed, bool paused) {
  keep(RecordEnd::Quit, "a new match was started");
  recorder_.started(state, game_speed, paused);
  match_started_ = std::time(nullptr);
}

void RecordKeeper::stepped(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks,
                           const MatchState& after) {
  recorder_.stepped(actions, tasks, after);
  if (after.result != MatchResult::Running) keep(RecordEnd::MatchOver, "the match is over");
}

void RecordKeeper::control(std::uint32_t frame, double game_speed, bool paused) { recorder_.control(frame, game_speed, paused); }

void RecordKeeper::keep(RecordEnd end, const std::string& reason) {
  if (!recorder_.hasMatch() || recorder_.finished() || recorder_.framesStepped() == 0) return;
  const bool over = recorder_.last().result != MatchResult::Running;
  recorder_.finish(over ? RecordEnd::MatchOver : end, true, over ? "the match is over" : reason);
  const Record record = recorder_.record();
  if (!to_.file.empty()) {
    try {
      saveRecord(to_.file, record);
      if (log_) log_("match record saved to " + to_.file.string());
    } catch (const std::exception& e) {
      if (log_) log_(std::string("could not save the match record: ") + e.what());
    }
  }
  if (to_.folder) {
    try {
      const auto path = saveToReplayFolder(*to_.folder, record, match_started_ ? match_started_ : std::time(nullptr));
      if (log_) log_("replay kept as " + path.string());
    } catch (const std::exception& e) {
      if (log_) log_(std::string("could not keep the replay: ") + e.what());
    }
  }
}

}  // namespace kumite
