#pragma once
// "Watch it at normal speed" (the paper's players asked to see their moves at real speed
// after commanding them in slow motion): a Session that shows a live match and, on demand,
// the last few seconds of it at 1.0x from the recorded frames, then the live match again
// where it stood. While the replay runs the live match is not updated at all: its state,
// its clock and its planners' inputs stay exactly as they were. Optionally it starts one by
// itself after each of the player's own scoring hits.

#include <memory>

#include "game/match_recorder.h"
#include "kumite/game/replay_session.h"
#include "kumite/game/session.h"

namespace kumite {

class ReplayTimeline;

/// A live match with instant replays.
class InstantReplaySession final : public Session {
 public:
  /// Game time an instant replay shows, s.
  static constexpr double kSeconds = 3.0;
  /// Frames after the player's scoring hit before the automatic replay starts (the hit and
  /// its follow-through are in it).
  static constexpr std::uint32_t kAfterHitFrames = 12;

  /// Shows `live`, whose frames `recorder` records (both outlive this).
  InstantReplaySession(Session& live, const MatchRecorder& recorder);
  ~InstantReplaySession() override;

  /// Starts an instant replay of the last kSeconds (fewer at the start of a match); false,
  /// with a message event, when nothing is recorded yet.
  bool startReplay();
  /// The same for frames `from` to `to` of the match so far (clamped to what is recorded).
  bool startReplay(std::uint32_t from, std::uint32_t to);
  /// Replays the hit `hardestHits()[i]` (2 s before it to 1 s after) at 1.0x; false if
  /// there is no such hit.
  bool replayHit(std::size_t i);
  /// The match's hardest scoring hits so far (fastest closing speed first, at most 3): what
  /// the match summary offers to watch again.
  const std::vector<Hit>& hardestHits() const { return hardest_; }
  /// Ends the instant replay now (back to the live match).
  void stopReplay();
  /// True while an instant replay runs.
  bool replaying() const { return replay_ != nullptr; }
  /// After each of the player's scoring hits, replay it by itself.
  void setAutoReplay(bool on) { auto_ = on; }
  /// Whether that is on.
  bool autoReplay() const { return auto_; }
  /// The live match.
  Session& live() { return live_; }

  void update(double wall_seconds) override;
  std::vector<SessionEvent> pollEvents() override;
  const Model& model() const override { return live_.model(); }
  const MatchState& current() const override;
  const MatchState& previous() const override;
  double blend() const override;
  int localFighter() const override { return live_.localFighter(); }
  std::array<FighterTasks, 2> tasks() const override;
  SessionStatus status() const override { return live_.status(); }
  /// Commands go to the live match, except during an instant replay (ignored then).
  void setTask(int hand, const Task& task) override;
  void setRail(double fraction) override;
  void setCrouch(double fraction) override;
  /// During an instant replay: pauses the replay; otherwise the live match.
  void setPaused(bool paused) override;
  bool paused() const override;
  /// The live match's speed (an instant replay always plays at 1.0x).
  void setGameSpeed(double speed) override;
  double gameSpeed() const override;
  void restart() override;

 private:
  Session& live_;
  const MatchRecorder& recorder_;
  std::shared_ptr<const ReplayTimeline> timeline_;
  std::unique_ptr<ReplaySession> replay_;
  std::vector<SessionEvent> events_;
  std::vector<Hit> hardest_;
  std::int64_t stop_at_ = -1;  // the frame the instant replay ends at (-1: the newest)
  bool auto_ = false;
  std::int64_t auto_at_ = -1;  // live frame at which the automatic replay starts
};

}  // namespace kumite
