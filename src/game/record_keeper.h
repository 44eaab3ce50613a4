#pragma once
// Keeps the records of a program's matches where the player asked (--record FILE: the
// latest match) and where the window keeps them without being asked (the replays folder,
// the last 20). Sits between a backend and its MatchRecorder: a match is saved as soon as
// it is over, when a new one starts, and when the program closes, so no match is lost.

#include <ctime>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "game/match_recorder.h"

namespace kumite {

/// Where records go.
struct RecordDestinations {
  std::filesystem::path file;                   ///< --record FILE (empty: none)
  std::optional<std::filesystem::path> folder;  ///< the replays folder (none: not kept there)
};

/// A recorder that saves each match it records.
class RecordKeeper final : public FrameObserver {
 public:
  /// Records matches of `model` with `setup`; `log` hears "match record saved to ..." and
  /// failures (a failed save never stops the match).
  RecordKeeper(const Model& model, RecorderSetup setup, RecordDestinations to, std::function<void(const std::string&)> log);
  ~RecordKeeper() override;

  void started(const MatchState& state, double game_speed, bool paused) override;
  void stepped(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks, const MatchState& after) override;
  void control(std::uint32_t frame, double game_speed, bool paused) override;

  /// Ends and saves the current match now, if it has frames and was not saved yet:
  /// MatchOver if its state says so, else `end` with `reason`.
  void keep(RecordEnd end, const std::string& reason);
  /// The recorder (the instant replay reads it).
  const MatchRecorder& recorder() const { return recorder_; }

 private:
  MatchRecorder recorder_;
  RecordDestinations to_;
  std::function<void(const std::string&)> log_;
  std::time_t match_started_ = 0;
};

}  // namespace kumite
